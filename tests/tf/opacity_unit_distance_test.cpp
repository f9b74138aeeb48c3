// Slicer/VTK scalarOpacityUnitDistance d mapped to vishist's opacity correction: the table holds per reference step
// Δ0, α' = 1 - (1-α)^(Δ0/d), so that at any step Δ = rΔ0 the corrected sample opacity 1 - (1-α')^r equals VTK's
// 1 - (1-α)^(Δ/d) (docs/semantics.md, Opacity correction). Closed forms on constant and ramp TFs.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <unistd.h>

#include <gtest/gtest.h>

#include "render/cpu_reference.hpp"
#include "tf/tf_export.hpp"
#include "tf/tf_import.hpp"
#include "tf/transfer_function.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

std::string data(const std::string& name) { return (test::project_dir() / "tests" / "data" / "tf" / name).string(); }

TransferFunction constant_tf(double alpha, double unit_distance) {
    TransferFunction tf;
    tf.opacity = {{0.0, alpha}, {1.0, alpha}};
    tf.opacity_unit_distance = unit_distance;
    tf.source = "<constant>";
    return tf;
}

TEST(OpacityUnitDistance, TableHoldsPerReferenceStep) {
    TransferFunction tf = constant_tf(0.3, 2.0);
    bind_reference_step(tf, {0.5, 1.0, 2.0});  // Δ0 = 0.5
    EXPECT_EQ(tf.reference_step, 0.5);
    const TfTable table = sample_table(tf, 8, 0.0, 1.0);
    for (double a : table.alpha) EXPECT_NEAR(a, 1.0 - std::pow(0.7, 0.25), 1e-15);
}

TEST(OpacityUnitDistance, CorrectedOpacityEqualsVtksAtEveryStep) {
    // Ramp α(x) = x: the conversion acts after interpolation, so entry i holds 1 - (1 - x_i)^(Δ0/d) exactly.
    TransferFunction tf;
    tf.opacity = {{0.0, 0.0}, {1.0, 1.0}};
    tf.opacity_unit_distance = 1.7;
    bind_reference_step(tf, {0.8, 0.6, 3.2000000476837158});  // Δ0 = 0.6
    const TfTable table = sample_table(tf, 16, 0.0, 1.0);
    for (int i = 0; i < 16; ++i) {
        const double x = (i + 0.5) / 16;
        EXPECT_NEAR(table.alpha[i], 1.0 - std::pow(1.0 - x, 0.6 / 1.7), 1e-15) << i;
        for (double r : {0.25, 0.987654, 1.0, 3.0}) {
            const double vtk = 1.0 - std::pow(1.0 - x, r * 0.6 / 1.7);  // VTK at step Δ = r Δ0 world units
            EXPECT_NEAR(corrected_opacity(table.alpha[i], r), vtk, 1e-14) << i << " r " << r;
        }
    }
}

TEST(OpacityUnitDistance, ExactAtZeroAndOneAndIdentityAtTheReferenceStep) {
    EXPECT_EQ(opacity_for_reference_step(0.0, 2.0, 0.5), 0.0);
    EXPECT_EQ(opacity_for_reference_step(1.0, 2.0, 0.5), 1.0);
    EXPECT_NEAR(opacity_for_reference_step(0.42, 0.5, 0.5), 0.42, 1e-16);
    // A unit distance smaller than Δ0 makes each reference step more opaque.
    EXPECT_NEAR(opacity_for_reference_step(0.5, 0.25, 0.5), 0.75, 1e-15);
}

TEST(OpacityUnitDistance, UnboundTfKeepsItsOwnOpacities) {
    const TfTable table = sample_table(constant_tf(0.3, 2.0), 4, 0.0, 1.0);
    for (double a : table.alpha) EXPECT_EQ(a, 0.3);
}

TEST(OpacityUnitDistance, ReadFromSlicerAndKeptByOurJson) {
    ImportedTf js = import_transfer_function(data("gradient.vp.json"));
    EXPECT_EQ(js.tf.opacity_unit_distance, 2.0);
    bind_reference_step(js.tf, {1.0, 1.0, 1.0});
    // Entry 4 of 10 over [0, 1000]: value 450, α = 0.8 * 250/400 = 0.5; per Δ0 = 1: 1 - 0.5^(1/2).
    EXPECT_NEAR(sample_table(js.tf, 10, 0, 1000).alpha[4], 1.0 - std::sqrt(0.5), 1e-15);

    const auto dir = std::filesystem::temp_directory_path() / ("vh_unit_distance_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string ours = (dir / "ours.json").string();
    write_transfer_function(js.tf, ours);
    const ImportedTf back = import_transfer_function(ours);
    EXPECT_EQ(back.tf.opacity_unit_distance, 2.0);
    const std::string exported = export_transfer_function(js.tf, "vishist", std::nullopt, "x");
    EXPECT_NE(exported.find("\"opacity_unit_distance\": 2.0"), std::string::npos);
    std::filesystem::remove_all(dir);
}

TEST(OpacityUnitDistance, NonPositiveUnitDistanceIsRefused) {
    const auto dir = std::filesystem::temp_directory_path() / ("vh_unit_distance_bad_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string path = (dir / "bad.json").string();
    {
        std::FILE* f = std::fopen(path.c_str(), "w");
        std::fputs("{\"opacity\": [[0, 0], [1, 1]], \"opacity_unit_distance\": 0}", f);
        std::fclose(f);
    }
    try {
        import_transfer_function(path);
        ADD_FAILURE() << "accepted opacity_unit_distance 0";
    } catch (const std::exception& e) {
        EXPECT_NE(std::string(e.what()).find("opacity_unit_distance"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vh
