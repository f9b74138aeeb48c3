# One GoogleTest executable per source folder (tests mirror src/); each test case is registered with CTest.
# Tests that read the larger datasets have a suite name starting with "Datasets": they get the CTest label `datasets`
# and read $VISHIST_DATA (default below); without that folder they report themselves skipped (ctest lists them
# under "did not run"), and `ctest -LE datasets` leaves them out. Everything else needs only the repository.
find_package(GTest REQUIRED)
include(GoogleTest)
set(VISHIST_DATASETS_DEFAULT "${CMAKE_SOURCE_DIR}/../shared/data")
if(DEFINED ENV{VISHIST_DATA} AND NOT "$ENV{VISHIST_DATA}" STREQUAL "")
  set(VISHIST_DATASETS_AT_CONFIGURE "$ENV{VISHIST_DATA}")
else()
  set(VISHIST_DATASETS_AT_CONFIGURE "${VISHIST_DATASETS_DEFAULT}")
endif()
if(IS_DIRECTORY "${VISHIST_DATASETS_AT_CONFIGURE}")
  message(STATUS "vishist tests: datasets folder ${VISHIST_DATASETS_AT_CONFIGURE} found: tests labelled `datasets` will run")
else()
  message(STATUS "vishist tests: no datasets folder at ${VISHIST_DATASETS_AT_CONFIGURE}: tests labelled `datasets` will "
                 "report themselves skipped (set VISHIST_DATA to run them)")
endif()
set(VISHIST_DATASET_TESTS "Datasets*:*/Datasets*")
file(GLOB VISHIST_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${VISHIST_TEST_DIRS})
  get_filename_component(dirname ${dir} NAME)
  if(IS_DIRECTORY ${dir} AND NOT dirname STREQUAL "support" AND NOT dirname STREQUAL "fuzz"
     AND NOT dirname STREQUAL "tools")
    get_filename_component(name ${dir} NAME)
    file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
    if(sources)
      add_executable(test_${name} ${sources} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
      target_include_directories(test_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
      target_link_libraries(test_${name} PRIVATE vishist_core GTest::gtest GTest::gtest_main)
      target_compile_definitions(test_${name} PRIVATE
        VISHIST_SHARED_DATA="${VISHIST_DATASETS_DEFAULT}"
        VISHIST_PROJECT_DIR="${CMAKE_SOURCE_DIR}")
      gtest_discover_tests(test_${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} DISCOVERY_TIMEOUT 120
        TEST_FILTER "-${VISHIST_DATASET_TESTS}" TEST_LIST test_${name}_repository PROPERTIES TIMEOUT 900)
      gtest_discover_tests(test_${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} DISCOVERY_TIMEOUT 120
        TEST_FILTER "${VISHIST_DATASET_TESTS}" TEST_LIST test_${name}_datasets
        PROPERTIES TIMEOUT 900 LABELS datasets)
    endif()
  endif()
endforeach()
if(TARGET vishist AND TARGET test_cl)
  add_dependencies(test_cl vishist)  # tests/cl/program_build_test.cpp runs it as the program-building child
endif()
# tests/serve: the studio server (src/serve), beside the CLI it is compared with bit for bit.
if(TARGET test_serve)
  target_link_libraries(test_serve PRIVATE vishist_serve)
  add_dependencies(test_serve vishist)
endif()
if(VISHIST_BUILD_TESTS AND TARGET vishist)
  include(${CMAKE_CURRENT_SOURCE_DIR}/browser/browser_tests.cmake)
endif()
if(TARGET vishist AND TARGET test_cli)
  add_dependencies(test_cli vishist)
  target_compile_definitions(test_cli PRIVATE VISHIST_BINARY="$<TARGET_FILE:vishist>")
endif()
# docs/cli.md is generated from --help (scripts/cli_reference.sh): this fails when an option changed and the reference
# was not regenerated.
if(TARGET vishist)
  add_test(NAME CliReference.DocsMatchTheHelp
    COMMAND bash -c "scripts/cli_reference.sh '$<TARGET_FILE:vishist>' '${CMAKE_CURRENT_BINARY_DIR}/cli.md' && diff -u docs/cli.md '${CMAKE_CURRENT_BINARY_DIR}/cli.md'"
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endif()
# The GPU configuration (8 x 8 work-groups of one ray each, local atomics, VH_SHARED_LOCAL=1) on PoCL's CPU device:
# the kernel tests against the CPU reference and the closed forms again, with VISHIST_KERNEL_CONFIG=gpu forcing it
# into every engine and renderer that takes the device's configuration (docs/performance.md).
if(TARGET test_render)
  add_test(NAME GpuConfiguration.RenderTestsAgainstTheReference
    COMMAND test_render "--gtest_filter=KernelInvariants.*:SlabTest.*:*/SlabTest.*:*TwoLayerTest.*:ExactTies.*:SweepTest.*:RenderTest.*:*RenderSlabTest.*:DeviceVolume.*:GpuConfigOnPocl.*")
  set_tests_properties(GpuConfiguration.RenderTestsAgainstTheReference PROPERTIES
    ENVIRONMENT VISHIST_KERNEL_CONFIG=gpu WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} TIMEOUT 900)
endif()
# EMD-hat is checked against GLPK's exact LP (a test-only dependency: libglpk-dev, scripts/setup.sh).
if(TARGET test_analysis)
  find_library(GLPK_LIBRARY glpk REQUIRED)
  find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
  target_include_directories(test_analysis PRIVATE ${GLPK_INCLUDE_DIR})
  target_link_libraries(test_analysis PRIVATE ${GLPK_LIBRARY})
endif()
add_subdirectory(fuzz)
# Reads one volume (peak-memory measurements of docs/reliability.md).
add_executable(read_volume_probe tools/read_volume_probe.cpp)
target_link_libraries(read_volume_probe PRIVATE vishist_core)
include(${CMAKE_CURRENT_SOURCE_DIR}/api/api_tests.cmake)
# src/dist: the split across MPI ranks; with MPI, the mpirun runs of tests/dist/mpi_cli_test.cpp.
if(TARGET test_dist)
  target_link_libraries(test_dist PRIVATE vishist_dist)
  if(VISHIST_MPI AND TARGET vishist)
    add_dependencies(test_dist vishist)
    target_compile_definitions(test_dist PRIVATE VISHIST_BINARY="$<TARGET_FILE:vishist>"
                                                 VISHIST_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
endif()
