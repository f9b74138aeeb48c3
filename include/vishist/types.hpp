// vishist's public value types: errors, volumes, devices, transfer functions, settings and results (stable API).
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace vishist {

// Every failure of the API: the message is the one-line message the CLI prints after "vishist: error: ".
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};
// A long call (histogram sweep, optimize) stopped because its progress callback returned false.
class Cancelled : public Error {
public:
    using Error::Error;
};

enum class VoxelType { UInt8, UInt16, Int16, Float32 };
std::string to_string(VoxelType type);       // "uint8", "uint16", "int16", "float32"
VoxelType parse_voxel_type(const std::string& name);  // throws Error
std::size_t voxel_size(VoxelType type);

// How a headerless raw file is laid out (the CLI's --dims/--type/--spacing/--endian/--byte-skip).
struct RawLayout {
    std::array<std::int64_t, 3> dims{0, 0, 0};
    VoxelType type = VoxelType::UInt8;
    std::array<double, 3> spacing{1.0, 1.0, 1.0};
    bool big_endian = false;
    std::uint64_t byte_skip = 0;
};

// A scalar volume on the host: x fastest, then y, then z. Cheap to copy (shared, immutable).
class Volume {
public:
    // .nrrd/.nhdr, .mhd/.mha, .nii/.nii.gz, or raw with `raw`. Throws Error naming the file.
    static Volume load(const std::string& path, const std::optional<RawLayout>& raw = std::nullopt);
    // Copies dims[0]*dims[1]*dims[2] voxels of `type` from caller memory (host byte order, x fastest).
    // `name` stands for the path in messages and histogram files. Throws Error for bad dims, spacing or values.
    static Volume from_memory(const void* voxels, std::array<std::int64_t, 3> dims, VoxelType type,
                              std::array<double, 3> spacing = {1.0, 1.0, 1.0}, const std::string& name = "<memory>");
    // Zero-copy: the volume reads the caller's dims[0]*dims[1]*dims[2] voxels in place (host byte order, x fastest)
    // for as long as it, a copy of it or a Session over it lives; `owner` (may be null) is held that long, and the
    // voxels must not change meanwhile. Throws Error like from_memory.
    static Volume borrow(std::shared_ptr<const void> owner, const void* voxels, std::array<std::int64_t, 3> dims,
                         VoxelType type, std::array<double, 3> spacing = {1.0, 1.0, 1.0},
                         const std::string& name = "<memory>");
    // Like from_memory, with the voxels gathered through byte strides (strides[0] between x neighbours, ...).
    static Volume from_strided(const void* voxels, std::array<std::int64_t, 3> dims,
                               std::array<std::int64_t, 3> byte_strides, VoxelType type,
                               std::array<double, 3> spacing = {1.0, 1.0, 1.0}, const std::string& name = "<memory>");

    std::array<std::int64_t, 3> dims() const;
    std::array<double, 3> spacing() const;
    VoxelType type() const;
    const std::string& name() const;
    std::pair<double, double> min_max() const;  // the default value range
    const void* data() const;                   // the voxels (host byte order)
    bool borrowed() const;                      // made by borrow: data() is the caller's memory

    struct Impl;
    explicit Volume(std::shared_ptr<const Impl> impl);
    const std::shared_ptr<const Impl>& impl() const { return impl_; }

private:
    std::shared_ptr<const Impl> impl_;
};

struct Device {
    std::string platform, name, type, version;
    int compute_units = 0;
    std::uint64_t global_memory = 0, local_memory = 0;
    bool fp64 = false;
    std::string description() const { return platform + ": " + name; }  // what `filter` matches
};
// Every OpenCL device of every platform (empty without an OpenCL platform).
std::vector<Device> devices();

struct OpacityPoint {
    double x = 0.0, alpha = 0.0;
};
struct ColorPoint {
    double x = 0.0;
    std::array<double, 3> rgb{1.0, 1.0, 1.0};
};
// A 1D piecewise-linear transfer function (docs/formats.md). x is normalised to [0,1] unless data_space.
struct TransferFunction {
    std::vector<OpacityPoint> opacity;
    std::vector<ColorPoint> color;
    bool data_space = false;
    std::string source = "transfer function";  // the file path, or what names it in messages
    // Our TF JSON or a ParaView preset; throws Error naming the file.
    static TransferFunction load(const std::string& path);
    static TransferFunction ramp();  // alpha = x, the CLI's default
    void save(const std::string& path) const;
    void validate() const;  // throws Error (NaN, alpha outside [0,1], unsorted x)
};

struct View {
    double yaw = 0.0, pitch = 0.0;  // degrees
};
// V yaws i*360/V at one pitch (the CLI's --views).
std::vector<View> view_sweep(int views, double pitch = 0.0);

enum class Precision { Double, Float };
std::string to_string(Precision precision);               // "double", "float"
Precision parse_precision(const std::string& name);       // throws Error

using ValueRange = std::optional<std::pair<double, double>>;  // a value range [lo, hi]; none: the volume's min/max

// The CLI's histogram options, with the same names, defaults and checks: one field per row of
// vishist/histogram_settings.def, whose HELP column says what each means (docs/cli.md).
struct HistogramSettings {
#define VISHIST_SETTING(NAME, TYPE, DEFAULT, ...) TYPE NAME = DEFAULT;
#include "histogram_settings.def"
#undef VISHIST_SETTING
};

struct Histogram {
    View view;
    std::vector<double> visibility;      // M_b = S_b / C_b
    std::vector<double> visibility_sum;  // S_b
    std::vector<std::uint64_t> count;    // C_b
    double ray_opacity_sum = 0.0;
    std::uint64_t terminated_rays = 0;
    double ert_bound = 0.0;
};

struct HistogramResult {
    std::vector<Histogram> views;
    HistogramSettings settings;
    std::pair<double, double> range{0.0, 0.0};
    int image_width = 0, image_height = 0, samples_per_ray = 0;
    std::string device, tf_source, volume;  // volume: its path or name
    std::array<std::int64_t, 3> volume_dims{0, 0, 0};
    std::array<double, 3> volume_spacing{1.0, 1.0, 1.0};
    std::string voxel_type;
    std::string plan;  // how it was computed (path, kernel, march, slabs, ... with reasons), JSON: settings.plan
    double compute_ms = 0.0;
    // The histogram file `vishist histogram --json` writes for the same inputs (docs/formats.md), without timing.
    std::string to_json() const;
    void save_json(const std::string& path) const;
};

// The CLI's render options with its defaults.
struct RenderSettings {
    double step = 1.0;
    double ray_spacing = 1.0;  // ignored when a size is given
    int tf_entries = 256;
    std::string interpolation = "trilinear";
    std::optional<std::pair<double, double>> range;
    std::array<double, 3> background{0.0, 0.0, 0.0};
    bool shading = false;
    Precision precision = Precision::Double;
};

// Rows from the top, 4 floats per pixel: R, G, B composited over the background exactly as `vishist render`
// computes them, and A = the ray's opacity 1 - T.
struct Image {
    int width = 0, height = 0;
    std::vector<float> rgba;
    void save_png(const std::string& path) const;  // 8-bit RGB, as the CLI writes
};

// Distances of docs/distances.md: "emd", "l1", "l2", "lp:P", "intersection", "quadratic", "match".
double distance(const std::vector<double>& a, const std::vector<double>& b, const std::string& metric = "emd");

struct Interval {
    double x0 = 0.0, x1 = 1.0;
};
// Goal of docs/search.md: goal_b = scale * M_b (or max(0, M_b + add)) on the bins the interval meets.
// Exactly one of scale and add is given. Throws Error.
std::vector<double> goal(const std::vector<double>& current, Interval interval, std::optional<double> scale,
                         std::optional<double> add = std::nullopt);

// Called with (done, total) units of work; return false to cancel (the call then throws Cancelled).
using ProgressFn = std::function<bool(std::uint64_t done, std::uint64_t total)>;

struct OptimizeRequest {
    std::string method = "ga";  // or "heuristic", "gradient" (its knots start from `start`'s control points)
    TransferFunction start = TransferFunction::ramp();
    std::optional<std::vector<double>> goal;  // a given goal; else from interval with scale/add
    Interval interval;
    std::optional<double> scale, add;
    View view;
    HistogramSettings settings;
    std::string metric = "emd";
    int population = 60, generations = 20, excluded = 15, elite = 1, intervals = 16;
    double p_c = 0.7, p_m = 0.01, random_share = 0.25;
    std::uint64_t seed = 1;
    std::optional<double> factor;  // heuristic only
};

struct OptimizeResult {
    std::vector<double> table;  // rows x entries opacities, row-major
    int entries = 0, rows = 1;
    std::string rows_are = "single";  // "single" or "slice" (the depth TF of the heuristic)
    std::vector<double> start_histogram, goal, result_histogram;
    double start_distance = 0.0, result_distance = 0.0;
    std::optional<double> increase_asked, increase_reached;
    std::uint64_t evaluations = 0;
    double wall_seconds = 0.0;
    std::string report_json;  // the report `vishist optimize --report` writes
    // The gradient method's result as control points (normalised x, the start's colour), what `vishist optimize
    // --method gradient -o` writes; nullopt for the table methods (ga, heuristic).
    std::optional<TransferFunction> tf;
    // Writes the result TF JSON `vishist optimize -o` writes (colour from `colors`).
    void save_tf(const std::string& path, const TransferFunction& colors = {}) const;
};

}  // namespace vishist
