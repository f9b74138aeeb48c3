# The library layer: the public API (include/vishist), the installed package vishist::vishist, the Python module.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The core goes into a shared library and a Python module, so it is position-independent.
set_target_properties(vishist_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

file(GLOB VISHIST_API_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/api/*.cpp)
add_library(vishist_api_objects OBJECT ${VISHIST_API_SOURCES})
set_target_properties(vishist_api_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(vishist_api_objects PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>)
target_link_libraries(vishist_api_objects PUBLIC vishist_core)
target_compile_options(vishist_api_objects PRIVATE -Wall -Wextra)

# libvishist.so: the public headers' implementation with the core linked in; users need nothing else at build time.
add_library(vishist_lib SHARED $<TARGET_OBJECTS:vishist_api_objects>)
add_library(vishist::vishist ALIAS vishist_lib)
set_target_properties(vishist_lib PROPERTIES OUTPUT_NAME vishist EXPORT_NAME vishist
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(vishist_lib PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(vishist_lib PUBLIC cxx_std_17)
target_link_libraries(vishist_lib PRIVATE vishist_core)

install(TARGETS vishist_lib EXPORT vishistTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/include/vishist DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT vishistTargets NAMESPACE vishist:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vishist)
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/vishistConfig.cmake.in
  ${CMAKE_BINARY_DIR}/vishistConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vishist)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/vishistConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/vishistConfig.cmake ${CMAKE_BINARY_DIR}/vishistConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vishist)

# The Python module, for Debian's interpreter (/usr/bin/python3, where python3-numpy and pybind11-dev live) unless
# Python_EXECUTABLE says otherwise. Built into build/python/vishist, importable with PYTHONPATH=build/python.
option(VISHIST_BUILD_PYTHON "Build the Python module (pybind11)" ON)
if(VISHIST_BUILD_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
  find_package(pybind11 CONFIG REQUIRED)
  set(VISHIST_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/vishist)
  pybind11_add_module(_vishist MODULE NO_EXTRAS ${CMAKE_SOURCE_DIR}/python/vishist_module.cpp
    $<TARGET_OBJECTS:vishist_api_objects>)
  target_link_libraries(_vishist PRIVATE vishist_core)
  target_include_directories(_vishist PRIVATE ${CMAKE_SOURCE_DIR}/include)
  set_target_properties(_vishist PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${VISHIST_PYTHON_DIR}
    CXX_VISIBILITY_PRESET hidden)
  file(GLOB VISHIST_PY_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/python/vishist/*.py)
  foreach(py ${VISHIST_PY_FILES})
    get_filename_component(name ${py} NAME)
    add_custom_command(TARGET _vishist POST_BUILD
      COMMAND ${CMAKE_COMMAND} -E copy_if_different ${py} ${VISHIST_PYTHON_DIR}/${name})
  endforeach()
endif()
