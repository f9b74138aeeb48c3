// OpenCL status codes by name, and the ClError message naming the call, the code and the device.
#include <gtest/gtest.h>

#include <CL/cl.h>
#include <CL/cl_ext.h>

#include <set>
#include <string>

#include "cl/cl_error.hpp"

namespace vh {
namespace {

TEST(ClErrorName, NamesTheStandardCodes) {
    EXPECT_STREQ(cl_error_name(CL_SUCCESS), "CL_SUCCESS");
    EXPECT_STREQ(cl_error_name(-1), "CL_DEVICE_NOT_FOUND");
    EXPECT_STREQ(cl_error_name(-5), "CL_OUT_OF_RESOURCES");
    EXPECT_STREQ(cl_error_name(-11), "CL_BUILD_PROGRAM_FAILURE");
    EXPECT_STREQ(cl_error_name(-30), "CL_INVALID_VALUE");
    EXPECT_STREQ(cl_error_name(-46), "CL_INVALID_KERNEL_NAME");
    EXPECT_STREQ(cl_error_name(-54), "CL_INVALID_WORK_GROUP_SIZE");
    EXPECT_STREQ(cl_error_name(-63), "CL_INVALID_GLOBAL_WORK_SIZE");
    EXPECT_STREQ(cl_error_name(CL_PLATFORM_NOT_FOUND_KHR), "CL_PLATFORM_NOT_FOUND_KHR");
}

// OpenCL 1.2 assigns 0..-19 and -30..-68; each has its own CL_ name.
TEST(ClErrorName, EveryOpenCl12CodeHasItsOwnName) {
    std::set<std::string> names;
    for (int code = 0; code >= -68; --code) {
        if (code < -19 && code > -30) continue;
        const std::string name = cl_error_name(code);
        EXPECT_NE(name, "CL_UNKNOWN_ERROR") << code;
        EXPECT_EQ(name.rfind("CL_", 0), 0u) << code;
        EXPECT_TRUE(names.insert(name).second) << name << " twice";
    }
    EXPECT_EQ(names.size(), 20u + 39u);
}

TEST(ClErrorName, UnknownCodesSayUnknown) {
    EXPECT_STREQ(cl_error_name(-9999), "CL_UNKNOWN_ERROR");
    EXPECT_STREQ(cl_error_name(17), "CL_UNKNOWN_ERROR");
}

TEST(ClError, MessageNamesCallCodeAndDevice) {
    const ClError e("clEnqueueNDRangeKernel(visibility_histogram)", -5, "Portable Computing Language: cpu");
    EXPECT_STREQ(e.what(),
                 "clEnqueueNDRangeKernel(visibility_histogram) failed with CL_OUT_OF_RESOURCES (-5) on Portable "
                 "Computing Language: cpu");
    EXPECT_EQ(e.code(), -5);
    const Error& base = e;  // main catches vh::Error
    EXPECT_NE(std::string(base.what()).find("CL_OUT_OF_RESOURCES"), std::string::npos);
}

}  // namespace
}  // namespace vh
