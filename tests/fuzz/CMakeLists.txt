# Fuzzing: the corpus replay runs in every build (CTest fuzz_corpus_replay); the libFuzzer harnesses need clang
# and -DVISHIST_FUZZ=ON (scripts/fuzz.sh configures build-fuzz that way and runs each target for N seconds).
add_executable(fuzz_corpus_replay replay_corpus.cpp fuzz_targets.cpp)
target_link_libraries(fuzz_corpus_replay PRIVATE vishist_core ZLIB::ZLIB)
add_test(NAME fuzz_corpus_replay COMMAND fuzz_corpus_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set_tests_properties(fuzz_corpus_replay PROPERTIES TIMEOUT 600 LABELS fuzz)

if(VISHIST_FUZZ)
  # The readers' closure only (no OpenCL, no images), so the instrumented fuzz build stays small.
  file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/core/*.cpp ${CMAKE_SOURCE_DIR}/src/io/*.cpp
       ${CMAKE_SOURCE_DIR}/src/tf/*.cpp ${CMAKE_SOURCE_DIR}/src/analysis/*.cpp)
  # fuzz_targets.cpp is compiled once here rather than once per harness.
  add_library(vishist_fuzz_readers STATIC ${fuzz_sources} ${CMAKE_SOURCE_DIR}/src/search/goal.cpp fuzz_targets.cpp)
  target_include_directories(vishist_fuzz_readers PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/kernels)
  target_link_libraries(vishist_fuzz_readers PUBLIC ZLIB::ZLIB nlohmann_json::nlohmann_json glm::glm gdcmMSFF
                        pugixml::pugixml BZip2::BZip2)
  # Every target shares one harness source, told its target by VISHIST_FUZZ_TARGET (fuzz_targets.hpp).
  foreach(name nrrd metaimage nifti nifti_gz tf histogram vti vtk nifti2 tf_xml tf_1dt tf_vp)
    add_executable(fuzz_${name} fuzz_harness.cpp)
    target_compile_definitions(fuzz_${name} PRIVATE VISHIST_FUZZ_TARGET="${name}")
    target_link_libraries(fuzz_${name} PRIVATE vishist_fuzz_readers)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
