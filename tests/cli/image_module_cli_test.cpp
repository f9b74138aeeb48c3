// The executable loads OpenImageIO (the module libvishist_oiio.so, src/cli/image_module.cpp) only when it writes an
// image: `histogram` never maps it (the peak-memory item of docs/performance.md), `render` loads it and writes a PNG.
#include <fstream>

#include <gtest/gtest.h>

#include "support/test_support.hpp"

namespace vh {
namespace {

// Runs the executable with the dynamic loader's report of every library it opens (LD_DEBUG=files) on stderr.
test::CliRun run_traced(const std::string& args, const std::filesystem::path& dir) {
    return test::run_vishist(args, dir, "LD_DEBUG=files");
}

TEST(ImageModuleCli, HistogramNeverLoadsOpenImageIO) {
    const auto dir = test::temp_dir("image-module-hist");
    const test::CliRun r = run_traced("histogram data/neghip.nhdr --bins 8 --json " + (dir / "h.json").string(), dir);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(std::filesystem::exists(dir / "h.json"));
    EXPECT_NE(r.err.find("libOpenCL"), std::string::npos) << "LD_DEBUG=files printed no library";
    EXPECT_EQ(r.err.find("libOpenImageIO"), std::string::npos);
    EXPECT_EQ(r.err.find("libvishist_oiio"), std::string::npos);
}

TEST(ImageModuleCli, RenderLoadsTheModuleAndWritesAPng) {
    const auto dir = test::temp_dir("image-module-render");
    const auto png = dir / "r.png";
    const test::CliRun r = run_traced("render data/neghip.nhdr -o " + png.string(), dir);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("libvishist_oiio.so"), std::string::npos);
    EXPECT_NE(r.err.find("libOpenImageIO"), std::string::npos);
    std::ifstream in(png, std::ios::binary);
    char signature[8] = {};
    in.read(signature, 8);
    EXPECT_EQ(std::string(signature, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

}  // namespace
}  // namespace vh
