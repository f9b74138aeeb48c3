// Device limits and OpenCL failures: a volume or buffer larger than the device's largest allocation (forced small
// with VISHIST_DEVICE_MEMORY_LIMIT) is refused before upload with the sizes and what to do; a launch the device
// rejects mid-run is reported with the kernel's name and the device.
#include <cstdlib>

#include <gtest/gtest.h>

#include "cl/cl_error.hpp"
#include "cl/cl_runtime.hpp"
#include "render/histogram_engine.hpp"
#include "support/cl_fixture.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

TfTable flat_tf(int entries) {
    TfTable tf;
    tf.entries = entries;
    tf.alpha.assign(entries, 0.01);
    return tf;
}

TEST(DeviceLimits, VolumeLargerThanTheLargestAllocationIsRefusedBeforeUpload) {
    const Volume volume = test::constant_volume({64, 64, 64}, 7);  // 262144 bytes
    ::setenv("VISHIST_DEVICE_MEMORY_LIMIT", "200K", 1);
    ClRuntime small;  // the same PoCL device, its limits capped at 200 KiB
    ::unsetenv("VISHIST_DEVICE_MEMORY_LIMIT");
    EXPECT_EQ(small.info().max_allocation, 204800u);
    EXPECT_EQ(small.info().global_memory, 204800u);
    try {
        HistogramEngine engine(small, volume);
        FAIL() << "no error";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("the volume <constant> needs one device buffer of 262144 bytes"), std::string::npos) << what;
        EXPECT_NE(what.find("largest allocation of " + small.description() + ", 204800 bytes"), std::string::npos) << what;
        EXPECT_NE(what.find("--device"), std::string::npos) << what;
    }
    // A limit above the volume but below volume + histograms: the launch is refused with the total.
    ::setenv("VISHIST_DEVICE_MEMORY_LIMIT", "262200", 1);
    ClRuntime tight;
    ::unsetenv("VISHIST_DEVICE_MEMORY_LIMIT");
    HistogramEngine engine(tight, volume);
    HistogramSettings settings;
    settings.bins = 4096;
    settings.ray_spacing = 4;
    try {
        engine.compute(flat_tf(settings.tf_entries), settings, {{0, 0}, {90, 0}});
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("of device memory at once, more than the 262200 bytes"), std::string::npos)
            << e.what();
    }
    // The real device is untouched.
    EXPECT_GT(test::runtime().info().max_allocation, 262144u);
}

TEST(DeviceLimits, RejectedLaunchNamesTheKernelAndTheDevice) {
    const Volume volume = test::constant_volume({8, 8, 8}, 3);
    KernelConfig config = default_kernel_config(test::runtime().info().type);
    config.group_width = 4096;  // 4096 x 64 work-items per group: more than any device allows
    config.group_height = 64;
    HistogramEngine engine(test::runtime(), volume, config);
    HistogramSettings settings;
    try {
        engine.compute(flat_tf(settings.tf_entries), settings, {{0, 0}});
        FAIL() << "no error";
    } catch (const ClError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("visibility_histogram"), std::string::npos) << what;
        EXPECT_NE(what.find(test::runtime().description()), std::string::npos) << what;
        EXPECT_NE(what.find("CL_INVALID_WORK_GROUP_SIZE"), std::string::npos) << what;
    }
}

}  // namespace
}  // namespace vh
