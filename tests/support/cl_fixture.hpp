// A process-wide OpenCL runtime for tests: fails (never skips) when no OpenCL device exists.
#pragma once
#include <memory>

#include <gtest/gtest.h>

#include "cl/cl_runtime.hpp"

namespace vh::test {

// The runtime on the first device (PoCL here); ASSERT-fails the test if there is none.
inline ClRuntime& runtime() {
    static std::unique_ptr<ClRuntime> instance;
    if (!instance) instance = std::make_unique<ClRuntime>();
    return *instance;
}

}  // namespace vh::test
