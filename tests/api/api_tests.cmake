# Tests of the library layer: the C++ API (test_api), the installed package with its example, the Python module
# (pytest on Debian's /usr/bin/python3) and `pip install .` into a virtual environment.
if(TARGET test_api)
  target_link_libraries(test_api PRIVATE vishist_api_objects)
  target_include_directories(test_api PRIVATE ${CMAKE_SOURCE_DIR}/include)
endif()
# Under VISHIST_SANITIZE the example is built with the same compiler and sanitizer flags as the library it loads.
set(install_test_sanitize "")
if(VISHIST_SANITIZE)
  string(JOIN " " install_test_cxx_flags ${VISHIST_SANITIZE_COMPILE_FLAGS})
  string(JOIN " " install_test_link_flags ${VISHIST_SANITIZE_LINK_FLAGS})
  set(install_test_sanitize -DEXAMPLE_CXX=${CMAKE_CXX_COMPILER} "-DEXAMPLE_CXX_FLAGS=${install_test_cxx_flags}"
      "-DEXAMPLE_LINK_FLAGS=${install_test_link_flags}")
endif()
add_test(NAME api.install_and_build_example
  COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DSOURCE=${CMAKE_SOURCE_DIR} ${install_test_sanitize}
          -DWORK=${CMAKE_BINARY_DIR}/install_test -DVOLUME=${CMAKE_SOURCE_DIR}/data/neghip.nhdr
          -DTF=${CMAKE_SOURCE_DIR}/data/neghip.tf.json -P ${CMAKE_CURRENT_SOURCE_DIR}/api/install_test.cmake)
set_tests_properties(api.install_and_build_example PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
if(TARGET _vishist)
  # Under VISHIST_SANITIZE python3 (not instrumented) loads the instrumented module only with the ASan runtime
  # preloaded, so it comes first; g++'s shared runtime (clang links its runtime statically into executables).
  set(python_test_preload "")
  if(VISHIST_SANITIZE)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      message(FATAL_ERROR "VISHIST_SANITIZE with the Python module needs g++ (its shared libasan is preloaded into "
                          "python3): configure with -DCMAKE_CXX_COMPILER=g++ or -DVISHIST_BUILD_PYTHON=OFF")
    endif()
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan_runtime
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    # libstdc++ too: python3 does not link it, and ASan's __cxa_throw interceptor finds the real one only if it is
    # loaded when the runtime starts (else the first C++ exception aborts with "real___cxa_throw != 0").
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so.6 OUTPUT_VARIABLE cxx_runtime
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    set(python_test_preload "LD_PRELOAD=${asan_runtime} ${cxx_runtime}")
  endif()
  add_test(NAME python.pytest COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/tests/python
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(python.pytest PROPERTIES TIMEOUT 900 ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;VISHIST_CLI=$<TARGET_FILE:vishist>;VISHIST_SHARED_DATA=${CMAKE_SOURCE_DIR}/../shared/data")
  add_test(NAME python.pip_install COMMAND ${CMAKE_SOURCE_DIR}/tests/python/pip_install_test.sh ${Python_EXECUTABLE}
    ${CMAKE_BINARY_DIR} ${CMAKE_BINARY_DIR}/pip_test)
  set_tests_properties(python.pip_install PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
  if(python_test_preload)
    set_property(TEST python.pytest python.pip_install APPEND PROPERTY ENVIRONMENT "${python_test_preload}")
  endif()
endif()
