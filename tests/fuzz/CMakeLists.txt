# Fuzzing: the corpus replay runs in every build (CTest fuzz_corpus_replay); the libFuzzer harnesses need clang
# and -DVISHIST_FUZZ=ON (scripts/fuzz.sh configures build-fuzz that way and runs each target for N seconds).
add_executable(fuzz_corpus_replay replay_corpus.cpp fuzz_targets.cpp)
target_link_libraries(fuzz_corpus_replay PRIVATE vishist_core ZLIB::ZLIB)
add_test(NAME fuzz_corpus_replay COMMAND fuzz_corpus_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set_tests_properties(fuzz_corpus_replay PROPERTIES TIMEOUT 600 LABELS fuzz)

if(VISHIST_FUZZ)
  foreach(name nrrd metaimage nifti nifti_gz tf histogram)
    add_executable(fuzz_${name} fuzz_${name}.cpp fuzz_targets.cpp)
    target_link_libraries(fuzz_${name} PRIVATE vishist_core ZLIB::ZLIB)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
