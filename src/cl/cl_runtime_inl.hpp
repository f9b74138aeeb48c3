// Template part of cl_runtime.hpp.
#pragma once
#include "cl/cl_error.hpp"

namespace vh {

template <typename F>
auto cl_call(const ClRuntime& runtime, const char* call, F&& f) -> decltype(f()) {
    try {
        return f();
    } catch (const cl::Error& e) {
        throw ClError(std::string(call) + " (" + e.what() + ")", e.err(), runtime.description());
    }
}

}  // namespace vh
