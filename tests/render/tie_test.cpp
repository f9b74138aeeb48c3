// Exact ties: nearest-sampling counts of the kernel equal the CPU reference exactly (both follow the rounding rule of
// docs/semantics.md) for float32-stored spacings, steps like 0.987654 and oblique views; and against an independent
// double evaluation of the SPEC formulas every disagreement is a sample within 1e-9 voxel of a tie or a face.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "io/volume_reader.hpp"
#include "render/cpu_reference.hpp"
#include "render/histogram_engine.hpp"
#include "render/sample_rule.hpp"
#include "render/view_geometry.hpp"
#include "support/cl_fixture.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

Volume random_volume(std::array<std::int64_t, 3> dims, std::array<double, 3> spacing, unsigned seed) {
    Volume v;
    v.path = "<random>";
    v.dims = dims;
    v.spacing = spacing;
    v.type = VoxelType::UInt8;
    v.data.resize(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]));
    std::mt19937 rng(seed);
    for (auto& b : v.data) b = static_cast<std::byte>(rng() & 0xff);
    return v;
}

TfTable ramp(int entries) {
    TfTable tf;
    tf.entries = entries;
    tf.alpha.resize(entries);
    for (int i = 0; i < entries; ++i) tf.alpha[i] = 0.05 * (i + 0.5) / entries;
    return tf;
}

struct Case {
    const char* name;
    Volume volume;
    std::vector<double> ray_spacings;  // coarser for the larger volume, so the reference stays quick
};

std::vector<Case> cases() {
    const double f32 = static_cast<double>(3.2000001f);  // 3.2000000476837158: a float32-stored spacing
    std::vector<Case> out;
    out.push_back({"float32 spacing 3.2000001", random_volume({17, 20, 13}, {f32, f32, static_cast<double>(1.5f)}, 1), {1.0, 0.5}});
    out.push_back({"spacing 0.5 1 2", random_volume({16, 12, 9}, {0.5, 1, 2}, 2), {1.0, 0.5}});
    out.push_back({"spacing 1 1 1, even/odd dims", random_volume({10, 11, 12}, {1, 1, 1}, 3), {1.0, 0.5}});
    out.push_back({"headsq (3.2 3.2 1.5)", read_volume((test::project_dir() / "data/headsq_quarter.nhdr").string()), {3.0}});
    return out;
}

const std::vector<View> kViews = {{0, 0}, {90, 0}, {0, 90}, {45, 0}, {37, 23}, {200, -40}, {135, 35.264389682754654}};

TEST(ExactTies, NearestCountsEqualTheReferenceExactly) {
    for (const Case& c : cases()) {
        HistogramEngine engine(test::runtime(), c.volume);
        for (double step : {1.0, 0.987654, 0.5}) {
            for (double ray_spacing : c.ray_spacings) {
                HistogramSettings settings;
                settings.interpolation = Interpolation::Nearest;
                settings.step = step;
                settings.ray_spacing = ray_spacing;
                settings.bins = 48;  // 256 / 48 is no power of two: bins come from their own division
                const TfTable tf = ramp(settings.tf_entries);
                const auto kernel = engine.compute(tf, settings, kViews);
                for (std::size_t v = 0; v < kViews.size(); ++v) {
                    const ViewHistogram ref = reference_histogram(c.volume, tf, settings, kViews[v]);
                    EXPECT_EQ(kernel[v].count, ref.count) << c.name << " step " << step << " ray spacing "
                                                          << ray_spacing << " view (" << kViews[v].yaw << ", "
                                                          << kViews[v].pitch << ")";
                    for (int b = 0; b < settings.bins; ++b)
                        EXPECT_NEAR(kernel[v].visibility_sum[b], ref.visibility_sum[b],
                                    1e-9 * ref.visibility_sum[b] + 1e-12)
                            << c.name << " bin " << b;
                }
            }
        }
    }
}

// The kernel's rule against the SPEC evaluated directly in double (world position o + (k+1/2) Δ d, then
// c = p/s + n/2 - 1/2): every sample where the two pick another voxel, or disagree on being inside, must lie within
// 1e-9 voxel of a tie (c + 1/2 an integer) or of a face. Reports how many such samples there are.
TEST(ExactTies, DisagreementsWithADirectDoubleEvaluationAreOnlyAtTies) {
    for (const Case& c : cases()) {
        std::uint64_t samples = 0, differ = 0, off_tie = 0;
        double worst_distance = 0.0;
        for (const View& view : kViews) {
            for (double step : {1.0, 0.987654}) {
                const ViewGeometry g = make_view_geometry(c.volume, view, step, c.ray_spacings.front());
                const SampleGrid grid(g, c.volume);
                for (int b = 0; b < g.height; ++b)
                    for (int a = 0; a < g.width; ++a)
                        for (int k = 0; k < g.samples_per_ray; ++k) {
                            const std::array<double, 3> rule = grid.position(a, b, k);
                            const glm::dvec3 p = g.sample_position(a, b, k);
                            std::array<double, 3> direct{};
                            for (int i = 0; i < 3; ++i)
                                direct[i] = (p[i] + c.volume.dims[i] * c.volume.spacing[i] / 2.0) / c.volume.spacing[i] - 0.5;
                            const bool in_rule = grid.inside(rule), in_direct = g.inside_box(p);
                            if (!in_rule && !in_direct) continue;
                            ++samples;
                            const bool same = in_rule == in_direct &&
                                              nearest_voxel(rule, c.volume.dims) == nearest_voxel(direct, c.volume.dims);
                            if (same) continue;
                            ++differ;
                            double distance = 1e300;  // to the nearest tie or face, in voxels
                            for (int i = 0; i < 3; ++i) {
                                distance = std::min(distance, std::abs(direct[i] + 0.5 - std::round(direct[i] + 0.5)));
                            }
                            worst_distance = std::max(worst_distance, distance);
                            if (distance > 1e-9) {
                                ++off_tie;
                                std::printf("  off-tie: view (%g, %g) step %g ray (%d, %d) sample %d: rule %.17g %.17g %.17g "
                                            "(inside %d), direct %.17g %.17g %.17g (inside %d)\n",
                                            view.yaw, view.pitch, step, a, b, k, rule[0], rule[1], rule[2], in_rule,
                                            direct[0], direct[1], direct[2], in_direct);
                            }
                        }
            }
        }
        std::printf("[ ties     ] %s: %llu samples, %llu pick another voxel than a direct double evaluation, "
                    "farthest from a tie %.3g voxel\n",
                    c.name, static_cast<unsigned long long>(samples), static_cast<unsigned long long>(differ),
                    worst_distance);
        EXPECT_EQ(off_tie, 0u) << c.name;
    }
}

// The classification rule at bin edges: integer data classify exactly (value 409 of 0..3272 is bin 4 of 32), and
// a value range given as float rounds as documented.
TEST(ExactTies, ClassificationFollowsTheDocumentedRounding) {
    const ValueClassifier cthead(0, 3272);
    EXPECT_EQ(cthead.cell(409, 32), 4);   // 409 * 32 / 3272 = 4 exactly
    EXPECT_EQ(cthead.cell(408, 32), 3);
    EXPECT_EQ(cthead.cell(3272, 32), 31);  // x = 1 goes into the last bin
    EXPECT_EQ(cthead.cell(-5, 32), 0);
    for (int v = 0; v <= 255; ++v) {
        const ValueClassifier c(0, 255);
        EXPECT_EQ(c.cell(v, 48), std::min(v * 48 / 255, 47)) << v;  // exact integer floor for integer data
    }
    const ValueClassifier flat(7, 7);
    EXPECT_EQ(flat.cell(7, 32), 0);
    // A non-integer range: lo and the span are rounded to float first, as the kernel receives them.
    const ValueClassifier odd(0.1, 0.7);
    const float lo_f = 0.1f, span_f = static_cast<float>(0.7 - 0.1);
    const double value = 0.4;
    EXPECT_EQ(odd.cell(value, 32), static_cast<int>(double(static_cast<float>(value) - lo_f) * 32 / double(span_f)));
}

}  // namespace
}  // namespace vh
