// The fuzz entry points shared by the libFuzzer harnesses and the corpus replay test: one per file format.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace vh::fuzz {

struct Target {
    const char* name;       // corpus folder name under tests/fuzz/corpus/
    const char* extension;  // the file name the reader sees ends with this
};

// nrrd, metaimage, nifti, nifti_gz (the input is gzipped before reading), tf, histogram (histogram and goal reader),
// vti, vtk, nifti2, tf_xml, tf_1dt, tf_vp.
const std::vector<Target>& targets();
const Target& target(const std::string& name);

// What one input did: accepted, or rejected with `error` (the one line the CLI would print).
struct Outcome {
    bool accepted = false;
    std::string error;
};

// Writes the input to a private temporary file and runs the target's readers on it. A vishist error is an
// expected outcome; its message must be one line that names the file, or check_outcome() reports it. Any other
// exception escapes (libFuzzer reports it as a crash; the replay test as a failure).
Outcome run_target(const Target& target, const std::uint8_t* data, std::size_t size);

// Empty when the outcome keeps the promises of docs/reliability.md; else what was broken.
std::string check_outcome(const Outcome& outcome, const std::string& path_prefix);

// The temporary folder the inputs are written to (one per process).
const std::string& scratch_dir();

}  // namespace vh::fuzz
