// OpenCL errors as exceptions naming the failing call, the error code's name and the device.
#pragma once
#include <string>

#include "core/error.hpp"

namespace vh {

// The CL_* name of an OpenCL status code, e.g. "CL_OUT_OF_RESOURCES".
const char* cl_error_name(int code);

class ClError : public Error {
public:
    ClError(const std::string& call, int code, const std::string& device);
    int code() const noexcept { return code_; }

private:
    int code_;
};

}  // namespace vh
