# One GoogleTest executable per source folder (tests mirror src/); each test case is registered with CTest.
find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB VISHIST_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${VISHIST_TEST_DIRS})
  get_filename_component(dirname ${dir} NAME)
  if(IS_DIRECTORY ${dir} AND NOT dirname STREQUAL "support")
    get_filename_component(name ${dir} NAME)
    file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
    if(sources)
      add_executable(test_${name} ${sources} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
      target_include_directories(test_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
      target_link_libraries(test_${name} PRIVATE vishist_core GTest::gtest GTest::gtest_main)
      target_compile_definitions(test_${name} PRIVATE
        VISHIST_SHARED_DATA="${CMAKE_SOURCE_DIR}/../shared/data"
        VISHIST_PROJECT_DIR="${CMAKE_SOURCE_DIR}")
      gtest_discover_tests(test_${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} DISCOVERY_TIMEOUT 120
        PROPERTIES TIMEOUT 900)
    endif()
  endif()
endforeach()
if(TARGET vishist AND TARGET test_cli)
  add_dependencies(test_cli vishist)
endif()
