# Tests of the library layer: the C++ API (test_api), the installed package with its example, the Python module
# (pytest on Debian's /usr/bin/python3) and `pip install .` into a virtual environment.
if(TARGET test_api)
  target_link_libraries(test_api PRIVATE vishist_api_objects)
  target_include_directories(test_api PRIVATE ${CMAKE_SOURCE_DIR}/include)
endif()
add_test(NAME api.install_and_build_example
  COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DSOURCE=${CMAKE_SOURCE_DIR}
          -DWORK=${CMAKE_BINARY_DIR}/install_test -DVOLUME=${CMAKE_SOURCE_DIR}/data/neghip.nhdr
          -DTF=${CMAKE_SOURCE_DIR}/data/neghip.tf.json -P ${CMAKE_CURRENT_SOURCE_DIR}/api/install_test.cmake)
set_tests_properties(api.install_and_build_example PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
if(TARGET _vishist)
  add_test(NAME python.pytest COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/tests/python
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(python.pytest PROPERTIES TIMEOUT 900 ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;VISHIST_CLI=$<TARGET_FILE:vishist>;VISHIST_SHARED_DATA=${CMAKE_SOURCE_DIR}/../shared/data")
  add_test(NAME python.pip_install COMMAND ${CMAKE_SOURCE_DIR}/tests/python/pip_install_test.sh ${Python_EXECUTABLE}
    ${CMAKE_BINARY_DIR} ${CMAKE_BINARY_DIR}/pip_test)
  set_tests_properties(python.pip_install PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
endif()
