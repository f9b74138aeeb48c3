// The packet kernel (kernels/visibility_packet.cl) against visibility.cl's kernel: the same histograms bit for bit
// (counts, fixed-point sums, ray opacity, terminated rays) on the shipped volumes, the datasets, every voxel type,
// axis and oblique views, both interpolations, early termination, depth and per-view TFs and every packet shape.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "io/volume_reader.hpp"
#include "render/histogram_engine.hpp"
#include "support/cl_fixture.hpp"
#include "support/histogram_expect.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

const Volume& dataset(const std::string& relative) { return test::cached_volume(relative); }

TfTable structured_tf(int entries) {
    TfTable tf;
    tf.entries = entries;
    tf.alpha.resize(entries);
    for (int i = 0; i < entries; ++i) {
        const double x = (i + 0.5) / entries;
        tf.alpha[i] = std::clamp(0.02 * x + 0.25 * std::exp(-std::pow((x - 0.6) / 0.08, 2)), 0.0, 1.0);
    }
    return tf;
}

KernelConfig scalar_config() {
    KernelConfig c = default_kernel_config(test::runtime().info().type);
    c.packet_kernel = false;
    return c;
}

KernelConfig packet_config(int width = 16, int tile_width = 16, int tile_height = 4, bool gather = true) {
    KernelConfig c = default_kernel_config(test::runtime().info().type);
    c.packet_kernel = true;
    c.packet_width = width;
    c.packet_tile_width = tile_width;
    c.packet_tile_height = tile_height;
    c.packet_gather = gather;
    return c;
}

void expect_same(const std::vector<ViewHistogram>& scalar, const std::vector<ViewHistogram>& packet,
                 const std::string& what) {
    test::expect_every_view_sampled(scalar, what);
    test::expect_same_histograms(scalar, packet, what);
}

// Both kernels on `volume` at the views, for trilinear and nearest sampling and two bin/entry layouts (one where the
// bins divide the entries, one where they do not).
void expect_packet_like_scalar(const Volume& volume, const std::string& name, double ray_spacing,
                               const std::vector<View>& views, const KernelConfig& packet = packet_config()) {
    HistogramEngine scalar(test::runtime(), volume, scalar_config()), vector(test::runtime(), volume, packet);
    for (Interpolation interpolation : {Interpolation::Trilinear, Interpolation::Nearest})
        for (auto [bins, entries] : {std::pair{32, 256}, std::pair{48, 100}}) {
            HistogramSettings settings;
            settings.ray_spacing = ray_spacing;
            settings.interpolation = interpolation;
            settings.bins = bins;
            settings.tf_entries = entries;
            const TfTable tf = structured_tf(entries);
            expect_same(scalar.compute(tf, settings, views), vector.compute(tf, settings, views),
                        name + (interpolation == Interpolation::Nearest ? " nearest " : " trilinear ") +
                            std::to_string(bins) + " bins");
        }
}

const std::vector<View> kViews = {{0, 0}, {37, 23}, {120, -50}, {90, 90}};

TEST(PacketKernel, EqualsTheScalarKernelOnTheShippedVolumes) {
    for (const char* name : {"data/engine_crop.nhdr", "data/headsq_quarter.nhdr", "data/neghip.nhdr"})
        expect_packet_like_scalar(dataset(name), name, 1.7, kViews);
}

TEST(PacketKernel, EqualsTheScalarKernelOnEveryVoxelType) {
    const Volume& bytes = dataset("data/neghip.nhdr");
    for (VoxelType type : {VoxelType::UInt16, VoxelType::Int16, VoxelType::Float32})
        expect_packet_like_scalar(test::widened(bytes, type), "neghip as " + std::to_string(static_cast<int>(type)), 1.3,
                                  kViews);
}

TEST(PacketKernel, EqualsTheScalarKernelForEveryPacketShapeAndWithoutGathers) {
    const Volume& volume = dataset("data/neghip.nhdr");
    for (KernelConfig shape : {packet_config(16, 32, 2), packet_config(8, 16, 4), packet_config(4, 8, 8),
                               packet_config(1, 3, 16), packet_config(16, 16, 4, false)})
        expect_packet_like_scalar(volume, "packet " + std::to_string(shape.packet_width), 1.0, {{0, 0}, {37, 23}},
                                  shape);
}

TEST(PacketKernel, EqualsTheScalarKernelOnThinAndTinyVolumes) {
    // One-voxel axes (the +1 neighbour stride is 0) and a volume of 4 voxels, the smallest the packet kernel takes.
    for (std::array<std::int64_t, 3> dims : {std::array<std::int64_t, 3>{1, 9, 7}, {9, 1, 5}, {6, 5, 1}, {2, 2, 1}}) {
        Volume volume = test::constant_volume(dims, 0.0);
        for (std::size_t i = 0; i < volume.data.size(); ++i) volume.data[i] = std::byte(static_cast<unsigned char>(i * 37 % 251));
        const std::string name = std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" + std::to_string(dims[2]);
        expect_packet_like_scalar(volume, name, 0.3, {{0, 0}, {37, 23}, {90, 0}});
        expect_packet_like_scalar(test::widened(volume, VoxelType::UInt16), name + " u16", 0.3, {{37, 23}});
    }
}

TEST(PacketKernel, EqualsTheScalarKernelWithEarlyTerminationAndTfRows) {
    const Volume& volume = dataset("data/engine_crop.nhdr");
    HistogramEngine scalar(test::runtime(), volume, scalar_config()), vector(test::runtime(), volume, packet_config());
    HistogramSettings settings;
    settings.ray_spacing = 1.5;
    TfTable strong = structured_tf(256);
    for (double& a : strong.alpha) a = std::min(1.0, a * 4.0);
    for (double ert : {0.05, 0.5}) {
        settings.ert = ert;
        const auto a = scalar.compute(strong, settings, kViews), b = vector.compute(strong, settings, kViews);
        ASSERT_GT(a[1].terminated_rays, 0u) << ert;
        expect_same(a, b, "ert " + std::to_string(ert));
    }
    settings.ert = 0.0;
    const ViewGeometry g = make_view_geometry(volume, {0, 0}, settings.step, settings.ray_spacing);
    TfTable depth;
    depth.entries = 256;
    depth.rows = g.samples_per_ray / 2;
    depth.row_kind = TfRows::PerSlice;
    for (int r = 0; r < depth.rows; ++r)
        for (int i = 0; i < 256; ++i) depth.alpha.push_back(strong.alpha[i] * (0.2 + 0.8 * r / depth.rows));
    expect_same(scalar.compute(depth, settings, kViews), vector.compute(depth, settings, kViews), "per slice");
    TfTable per_view;
    per_view.entries = 256;
    per_view.rows = 3;
    per_view.row_kind = TfRows::PerView;
    for (int r = 0; r < 3; ++r)
        for (int i = 0; i < 256; ++i) per_view.alpha.push_back(r == 1 ? 1.0 - strong.alpha[i] : strong.alpha[i] / (r + 1));
    expect_same(scalar.compute(per_view, settings, kViews), vector.compute(per_view, settings, kViews), "per view");
}

TEST(PacketKernel, RejectsATileThatIsNotWholePackets) {
    const Volume& volume = dataset("data/neghip.nhdr");
    HistogramEngine engine(test::runtime(), volume, packet_config(16, 24, 4));
    EXPECT_THROW(engine.compute(structured_tf(256), HistogramSettings{}, {{0, 0}}), UsageError);
}

TEST(DatasetsPacketKernel, EqualsTheScalarKernelOnEveryDataset) {
    VISHIST_REQUIRE_DATASETS();
    for (const char* name : {"cthead/CThead.nhdr", "engine/engine.nhdr", "mri_colin27/ch2.nhdr", "neghip/neghip.nhdr",
                             "lidc2_chest_ct/LIDC2.nhdr", "headsq_quarter_mri/headsq_quarter.nhdr"})
        expect_packet_like_scalar(dataset(name), name, 1.0, {{0, 0}, {37, 23}, {200, -65}});
}

}  // namespace
}  // namespace vh
