// Tests of `vishist devices` (src/cli/cmd_devices.cpp): one line per device with its capabilities, and one error line
// when no OpenCL platform is installed.
#include <gtest/gtest.h>

#include <regex>
#include <sstream>

#include "support/test_support.hpp"

namespace vh {
namespace {

TEST(CmdDevices, ListsEachDeviceOnOneLineWithItsCapabilities) {
    const test::CliRun r = test::run_vishist("devices", test::temp_dir("devices"));
    ASSERT_EQ(r.status, 0) << r.err;
    std::istringstream lines(r.out);
    const std::regex line(R"(^(\d+): .+: .+ \[\w+, \d+ compute units, [0-9.]+ GiB, local \d+ KiB, fp64 (yes|no), )"
                          R"(int64 atomics (yes|no)\] OpenCL .*$)");
    int count = 0;
    bool pocl = false;
    for (std::string l; std::getline(lines, l); ++count) {
        std::smatch m;
        ASSERT_TRUE(std::regex_match(l, m, line)) << l;
        EXPECT_EQ(std::stoi(m[1]), count) << l;
        pocl = pocl || l.find("Portable Computing Language") != std::string::npos;
    }
    EXPECT_GE(count, 1);
    EXPECT_TRUE(pocl) << "the tests run on PoCL's CPU device:\n" << r.out;
}

TEST(CmdDevices, NoOpenClPlatformIsOneErrorLine) {
    // The ICD loader reads the vendors from OCL_ICD_VENDORS: an empty folder means no platform at all.
    const auto dir = test::temp_dir("devices-none");
    const test::CliRun r = test::run_vishist("devices", dir, "OCL_ICD_VENDORS=" + dir.string());
    EXPECT_EQ(r.status, 1);
    EXPECT_EQ(r.out, "");
    EXPECT_NE(r.err.find("vishist: error: "), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
}

}  // namespace
}  // namespace vh
