// The Python module vishist._vishist: the C++ API on numpy arrays, with the GIL released during device work.
#include <cstring>
#include <memory>
#include <optional>
#include <type_traits>

#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <vishist/vishist.hpp>

namespace py = pybind11;
using namespace vishist;

namespace {

// numpy dtype -> voxel type; anything else is rejected with the accepted list.
VoxelType voxel_type_of(const py::dtype& dtype) {
    if (dtype.is(py::dtype::of<std::uint8_t>())) return VoxelType::UInt8;
    if (dtype.is(py::dtype::of<std::uint16_t>())) return VoxelType::UInt16;
    if (dtype.is(py::dtype::of<std::int16_t>())) return VoxelType::Int16;
    if (dtype.is(py::dtype::of<float>())) return VoxelType::Float32;
    throw Error("volume arrays must be uint8, uint16, int16 or float32 in native byte order (got " +
                py::str(static_cast<py::handle>(dtype)).cast<std::string>() + "); convert with .astype()");
}

// A 3D array indexed [z, y, x] (order "zyx", C order is x fastest) or [x, y, z] (order "xyz", e.g. nibabel).
// An array whose memory is x fastest without gaps (C order with "zyx", Fortran order with "xyz") is borrowed, not copied, unless `copy`: the Volume holds a reference to the array
// (released with the GIL held), so numpy keeps the buffer alive while the Volume or a Session over it lives.
Volume volume_from_array(const py::array& array, std::array<double, 3> spacing, const std::string& order,
                         const std::string& name, bool copy) {
    if (array.ndim() != 3) throw Error(name + ": volume arrays must be 3D (got " + std::to_string(array.ndim()) + "D)");
    if (order != "zyx" && order != "xyz") throw Error("order must be \"zyx\" or \"xyz\" (got \"" + order + "\")");
    const VoxelType type = voxel_type_of(array.dtype());
    std::array<std::int64_t, 3> dims, strides;
    for (int a = 0; a < 3; ++a) {
        const int axis = order == "zyx" ? 2 - a : a;
        dims[a] = array.shape(axis);
        strides[a] = array.strides(axis);
    }
    const auto size = static_cast<std::int64_t>(voxel_size(type));
    if (strides[0] == size && strides[1] == size * dims[0] && strides[2] == size * dims[0] * dims[1]) {
        if (copy) return Volume::from_memory(array.data(), dims, type, spacing, name);
        std::shared_ptr<const void> owner(new py::object(array), [](const void* p) {
            py::gil_scoped_acquire gil;
            delete static_cast<const py::object*>(p);
        });
        return Volume::borrow(std::move(owner), array.data(), dims, type, spacing, name);
    }
    return Volume::from_strided(array.data(), dims, strides, type, spacing, name);
}

// A progress callable for code running without the GIL: takes the GIL per call, turns a False return into
// cancellation, and keeps a Python exception raised by the callback to re-raise after the call.
struct PyProgress {
    std::shared_ptr<py::object> callback;
    std::shared_ptr<std::optional<py::error_already_set>> raised = std::make_shared<std::optional<py::error_already_set>>();

    explicit PyProgress(const py::object& cb)
        : callback(cb.is_none() ? nullptr : new py::object(cb), [](py::object* p) {
              py::gil_scoped_acquire gil;
              delete p;
          }) {}
    ProgressFn fn() const {
        if (!callback) return {};
        auto cb = callback;
        auto err = raised;
        return [cb, err](std::uint64_t done, std::uint64_t total) {
            py::gil_scoped_acquire gil;
            try {
                py::object r = (*cb)(done, total);
                return r.is_none() || r.cast<bool>();
            } catch (py::error_already_set& e) {
                err->emplace(std::move(e));
                return false;
            }
        };
    }
    void rethrow() const {
        if (raised->has_value()) {
            py::error_already_set e = std::move(**raised);
            raised->reset();
            throw e;
        }
    }
};

py::array_t<double> to_array(const std::vector<double>& v) { return py::array_t<double>(v.size(), v.data()); }

py::object optional_number(const std::optional<double>& v) { return v ? py::object(py::float_(*v)) : py::none(); }

// A keyword's value as a setting's type (vishist/histogram_settings.def): precision by name or as a Precision, a
// range as LO, HI or None; a value of the wrong kind is an Error naming the setting.
template <class T>
T setting_from_python(const py::handle& value, const char* name) {
    try {
        if constexpr (std::is_same_v<T, Precision>) {
            if (py::isinstance<py::str>(value)) return parse_precision(value.cast<std::string>());
        } else if constexpr (std::is_same_v<T, ValueRange>) {
            if (value.is_none()) return std::nullopt;
            const py::sequence pair = value.cast<py::sequence>();
            if (pair.size() != 2) throw Error(std::string(name) + " takes (lo, hi), got " + py::repr(value).cast<std::string>());
            return std::pair{pair[0].cast<double>(), pair[1].cast<double>()};
        }
        return value.cast<T>();
    } catch (const py::cast_error&) {
        throw Error("setting " + std::string(name) + " cannot take " + py::repr(value).cast<std::string>());
    }
}

template <class T>
py::object setting_to_python(const T& value) {
    if constexpr (std::is_same_v<T, Precision>) return py::str(to_string(value));
    else return py::cast(value);
}

// Every setting's name, in table order.
py::tuple histogram_setting_names() {
    py::list names;
#define VISHIST_SETTING(NAME, ...) names.append(#NAME);
#include <vishist/histogram_settings.def>
#undef VISHIST_SETTING
    return py::tuple(names);
}

// The settings a dict of keywords gives; an unknown key is an Error listing the known ones.
HistogramSettings histogram_settings_from(const py::dict& values) {
    HistogramSettings out;
    for (const auto& [key, value] : values) {
        const std::string name = py::str(key).cast<std::string>();
        bool known = false;
#define VISHIST_SETTING(NAME, TYPE, ...)                               \
        if (name == #NAME) {                                           \
            out.NAME = setting_from_python<TYPE>(value, #NAME);        \
            known = true;                                              \
        }
#include <vishist/histogram_settings.def>
#undef VISHIST_SETTING
        if (!known) {
            std::string list;
            for (const py::handle n : histogram_setting_names()) list += (list.empty() ? "" : ", ") + n.cast<std::string>();
            throw Error("unknown setting '" + name + "' (known: " + list + ")");
        }
    }
    return out;
}

// Every setting by name (precision by name), as the result's settings dict shows them.
py::dict histogram_settings_dict(const HistogramSettings& s) {
    py::dict out;
#define VISHIST_SETTING(NAME, ...) out[#NAME] = setting_to_python(s.NAME);
#include <vishist/histogram_settings.def>
#undef VISHIST_SETTING
    return out;
}

}  // namespace

PYBIND11_MODULE(_vishist, m) {
    m.doc() = "vishist: visibility histograms for direct volume rendering, computed with OpenCL";
    static py::exception<Error> error(m, "Error");
    static py::exception<Cancelled> cancelled(m, "Cancelled", error.ptr());
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const Cancelled& e) {
            cancelled(e.what());
        } catch (const Error& e) {
            error(e.what());
        }
    });

    py::enum_<Precision>(m, "Precision").value("double", Precision::Double).value("float", Precision::Float);

    py::class_<View>(m, "View")
        .def(py::init([](double yaw, double pitch) { return View{yaw, pitch}; }), py::arg("yaw") = 0.0,
             py::arg("pitch") = 0.0)
        .def_readwrite("yaw", &View::yaw)
        .def_readwrite("pitch", &View::pitch)
        .def("__repr__", [](const View& v) {
            return "View(yaw=" + py::repr(py::float_(v.yaw)).cast<std::string>() +
                   ", pitch=" + py::repr(py::float_(v.pitch)).cast<std::string>() + ")";
        });
    m.def("view_sweep", &view_sweep, py::arg("views"), py::arg("pitch") = 0.0, "V yaws i*360/V at one pitch");

    py::class_<Device>(m, "Device")
        .def_readonly("platform", &Device::platform)
        .def_readonly("name", &Device::name)
        .def_readonly("type", &Device::type)
        .def_readonly("version", &Device::version)
        .def_readonly("compute_units", &Device::compute_units)
        .def_readonly("global_memory", &Device::global_memory)
        .def_readonly("local_memory", &Device::local_memory)
        .def_readonly("fp64", &Device::fp64)
        .def_property_readonly("description", &Device::description)
        .def("__repr__", [](const Device& d) { return "Device('" + d.description() + "', " + d.type + ")"; });
    m.def("devices", &devices, "Every OpenCL device of every platform");

    py::class_<Volume>(m, "Volume")
        .def_static("load", [](const std::string& path, py::object dims, const std::string& type, py::object spacing,
                               bool big_endian, std::uint64_t byte_skip) {
                        std::optional<RawLayout> raw;
                        if (!dims.is_none()) {
                            RawLayout layout;
                            layout.dims = dims.cast<std::array<std::int64_t, 3>>();
                            layout.type = parse_voxel_type(type);
                            if (!spacing.is_none()) layout.spacing = spacing.cast<std::array<double, 3>>();
                            layout.big_endian = big_endian;
                            layout.byte_skip = byte_skip;
                            raw = layout;
                        }
                        py::gil_scoped_release release;
                        return Volume::load(path, raw);
                    },
                    py::arg("path"), py::arg("dims") = py::none(), py::arg("type") = "uint8",
                    py::arg("spacing") = py::none(), py::arg("big_endian") = false, py::arg("byte_skip") = 0)
        .def_static("from_array", &volume_from_array, py::arg("array"),
                    py::arg("spacing") = std::array<double, 3>{1.0, 1.0, 1.0}, py::arg("order") = "zyx",
                    py::arg("name") = "<array>", py::arg("copy") = false)
        .def_property_readonly("dims", &Volume::dims)
        .def_property_readonly("spacing", &Volume::spacing)
        .def_property_readonly("type", [](const Volume& v) { return to_string(v.type()); })
        .def_property_readonly("name", &Volume::name)
        .def_property_readonly("min_max", &Volume::min_max)
        .def_property_readonly("borrowed", &Volume::borrowed, "True when the voxels are a numpy array's memory (no copy)")
        .def_property_readonly("data_address", [](const Volume& v) { return reinterpret_cast<std::uintptr_t>(v.data()); },
                               "Address of the voxels (equals array.ctypes.data for a borrowed array)")
        .def("to_array", [](const Volume& v) {
            const auto d = v.dims();
            const std::vector<py::ssize_t> shape{d[2], d[1], d[0]};
            const char* formats[] = {"B", "H", "h", "f"};
            const py::dtype dtype(formats[static_cast<int>(v.type())]);
            py::array out(dtype, shape);
            std::memcpy(out.mutable_data(), v.data(), static_cast<std::size_t>(out.nbytes()));
            return out;
        }, "A copy of the voxels as an array indexed [z, y, x]");

    py::class_<TransferFunction>(m, "TransferFunction")
        .def(py::init<>())
        .def_static("load", &TransferFunction::load, py::arg("path"))
        .def_static("ramp", &TransferFunction::ramp)
        .def_readwrite("data_space", &TransferFunction::data_space)
        .def_readwrite("source", &TransferFunction::source)
        .def_property("opacity",
                      [](const TransferFunction& tf) {
                          py::list out;
                          for (const auto& p : tf.opacity) out.append(py::make_tuple(p.x, p.alpha));
                          return out;
                      },
                      [](TransferFunction& tf, const std::vector<std::array<double, 2>>& points) {
                          tf.opacity.clear();
                          for (const auto& p : points) tf.opacity.push_back({p[0], p[1]});
                      })
        .def_property("color",
                      [](const TransferFunction& tf) {
                          py::list out;
                          for (const auto& p : tf.color) out.append(py::make_tuple(p.x, p.rgb[0], p.rgb[1], p.rgb[2]));
                          return out;
                      },
                      [](TransferFunction& tf, const std::vector<std::array<double, 4>>& points) {
                          tf.color.clear();
                          for (const auto& p : points) tf.color.push_back({p[0], {p[1], p[2], p[3]}});
                      })
        .def("save", &TransferFunction::save, py::arg("path"))
        .def("validate", &TransferFunction::validate);

    py::class_<HistogramSettings> settings(m, "HistogramSettings");
    settings.def(py::init<>())
        .def(py::init(&histogram_settings_from), py::arg("values"), "From a dict of settings (HISTOGRAM_SETTINGS)")
        .def("to_dict", &histogram_settings_dict);
#define VISHIST_SETTING(NAME, ...) settings.def_readwrite(#NAME, &HistogramSettings::NAME);
#include <vishist/histogram_settings.def>
#undef VISHIST_SETTING
    m.attr("HISTOGRAM_SETTINGS") = histogram_setting_names();

    py::class_<RenderSettings>(m, "RenderSettings")
        .def(py::init<>())
        .def_readwrite("step", &RenderSettings::step)
        .def_readwrite("ray_spacing", &RenderSettings::ray_spacing)
        .def_readwrite("tf_entries", &RenderSettings::tf_entries)
        .def_readwrite("interpolation", &RenderSettings::interpolation)
        .def_readwrite("range", &RenderSettings::range)
        .def_readwrite("background", &RenderSettings::background)
        .def_readwrite("shading", &RenderSettings::shading)
        .def_readwrite("precision", &RenderSettings::precision);

    py::class_<Histogram>(m, "Histogram")
        .def_property_readonly("view", [](const Histogram& h) { return h.view; })
        .def_property_readonly("visibility", [](const Histogram& h) { return to_array(h.visibility); })
        .def_property_readonly("visibility_sum", [](const Histogram& h) { return to_array(h.visibility_sum); })
        .def_property_readonly("count", [](const Histogram& h) {
            return py::array_t<std::uint64_t>(h.count.size(), h.count.data());
        })
        .def_readonly("ray_opacity_sum", &Histogram::ray_opacity_sum)
        .def_readonly("terminated_rays", &Histogram::terminated_rays)
        .def_readonly("ert_bound", &Histogram::ert_bound);

    py::class_<HistogramResult>(m, "HistogramResult")
        .def_readonly("views", &HistogramResult::views)
        .def_readonly("settings", &HistogramResult::settings)
        .def_readonly("range", &HistogramResult::range)
        .def_readonly("image_width", &HistogramResult::image_width)
        .def_readonly("image_height", &HistogramResult::image_height)
        .def_readonly("samples_per_ray", &HistogramResult::samples_per_ray)
        .def_readonly("device", &HistogramResult::device)
        .def_readonly("tf_source", &HistogramResult::tf_source)
        .def_readonly("volume", &HistogramResult::volume)
        .def_readonly("compute_ms", &HistogramResult::compute_ms)
        .def("to_json", &HistogramResult::to_json)
        .def("save_json", &HistogramResult::save_json, py::arg("path"));

    py::class_<OptimizeRequest>(m, "OptimizeRequest")
        .def(py::init<>())
        .def_readwrite("method", &OptimizeRequest::method)
        .def_readwrite("start", &OptimizeRequest::start)
        .def_readwrite("goal", &OptimizeRequest::goal)
        .def_property("interval", [](const OptimizeRequest& r) { return py::make_tuple(r.interval.x0, r.interval.x1); },
                      [](OptimizeRequest& r, std::array<double, 2> in) { r.interval = {in[0], in[1]}; })
        .def_readwrite("scale", &OptimizeRequest::scale)
        .def_readwrite("add", &OptimizeRequest::add)
        .def_readwrite("view", &OptimizeRequest::view)
        .def_readwrite("settings", &OptimizeRequest::settings)
        .def_readwrite("metric", &OptimizeRequest::metric)
        .def_readwrite("population", &OptimizeRequest::population)
        .def_readwrite("generations", &OptimizeRequest::generations)
        .def_readwrite("excluded", &OptimizeRequest::excluded)
        .def_readwrite("elite", &OptimizeRequest::elite)
        .def_readwrite("intervals", &OptimizeRequest::intervals)
        .def_readwrite("p_c", &OptimizeRequest::p_c)
        .def_readwrite("p_m", &OptimizeRequest::p_m)
        .def_readwrite("random_share", &OptimizeRequest::random_share)
        .def_readwrite("seed", &OptimizeRequest::seed)
        .def_readwrite("factor", &OptimizeRequest::factor);

    py::class_<OptimizeResult>(m, "OptimizeResult")
        .def_property_readonly("table", [](const OptimizeResult& r) {
            py::array_t<double> a({r.rows, r.entries});
            std::memcpy(a.mutable_data(), r.table.data(), r.table.size() * sizeof(double));
            return a;
        })
        .def_readonly("rows_are", &OptimizeResult::rows_are)
        .def_property_readonly("start_histogram", [](const OptimizeResult& r) { return to_array(r.start_histogram); })
        .def_property_readonly("goal", [](const OptimizeResult& r) { return to_array(r.goal); })
        .def_property_readonly("result_histogram", [](const OptimizeResult& r) { return to_array(r.result_histogram); })
        .def_readonly("start_distance", &OptimizeResult::start_distance)
        .def_readonly("result_distance", &OptimizeResult::result_distance)
        .def_property_readonly("increase_asked", [](const OptimizeResult& r) { return optional_number(r.increase_asked); })
        .def_property_readonly("increase_reached", [](const OptimizeResult& r) { return optional_number(r.increase_reached); })
        .def_readonly("evaluations", &OptimizeResult::evaluations)
        .def_readonly("wall_seconds", &OptimizeResult::wall_seconds)
        .def_readonly("report_json", &OptimizeResult::report_json)
        .def("save_tf", &OptimizeResult::save_tf, py::arg("path"), py::arg("colors") = TransferFunction{});

    m.def("save_png", [](const py::array_t<float, py::array::c_style | py::array::forcecast>& image,
                         const std::string& path) {
              if (image.ndim() != 3 || (image.shape(2) != 4 && image.shape(2) != 3))
                  throw Error(path + ": save_png takes an H x W x 4 (or x 3) image");
              Image out;
              out.height = static_cast<int>(image.shape(0));
              out.width = static_cast<int>(image.shape(1));
              const auto channels = image.shape(2);
              out.rgba.assign(4 * static_cast<std::size_t>(out.width) * out.height, 1.0f);
              const float* src = image.data();
              for (std::size_t p = 0; p < static_cast<std::size_t>(out.width) * out.height; ++p)
                  for (int c = 0; c < channels; ++c) out.rgba[4 * p + c] = src[channels * p + c];
              py::gil_scoped_release release;
              out.save_png(path);
          },
          py::arg("image"), py::arg("path"), "Writes the RGB of an image as 8-bit PNG, as `vishist render` does");
    m.def("distance", &distance, py::arg("a"), py::arg("b"), py::arg("metric") = "emd");
    m.def("goal", [](const std::vector<double>& current, std::array<double, 2> interval, std::optional<double> scale,
                     std::optional<double> add) { return to_array(goal(current, {interval[0], interval[1]}, scale, add)); },
          py::arg("current"), py::arg("interval"), py::arg("scale") = py::none(), py::arg("add") = py::none());

    py::class_<Session>(m, "Session")
        .def(py::init([](const Volume& volume, std::optional<std::string> device) {
                 py::gil_scoped_release release;
                 return std::make_unique<Session>(volume, device);
             }),
             py::arg("volume"), py::arg("device") = py::none())
        .def_property_readonly("volume", &Session::volume)
        .def_property_readonly("device", &Session::device)
        .def_property_readonly("cached_views", &Session::cached_views)
        .def("histogram", [](Session& s, const TransferFunction& tf, const std::vector<View>& views,
                             const HistogramSettings& settings, py::object progress) {
                 PyProgress p(progress);
                 std::optional<HistogramResult> out;
                 {
                     ProgressFn fn = p.fn();
                     py::gil_scoped_release release;
                     try {
                         out = s.histogram(tf, views, settings, fn);
                     } catch (const Cancelled&) {
                         py::gil_scoped_acquire gil;
                         p.rethrow();
                         throw;
                     }
                 }
                 return std::move(*out);
             },
             py::arg("tf"), py::arg("views"), py::arg("settings"), py::arg("progress") = py::none())
        .def("histograms", [](Session& s, const std::vector<TransferFunction>& tfs, const View& view,
                              const HistogramSettings& settings) {
                 py::gil_scoped_release release;
                 return s.histograms(tfs, view, settings);
             },
             py::arg("tfs"), py::arg("view"), py::arg("settings"))
        .def("render", [](Session& s, const TransferFunction& tf, const View& view,
                          std::optional<std::pair<int, int>> size, const RenderSettings& settings) {
                 Image image;
                 {
                     py::gil_scoped_release release;
                     image = s.render(tf, view, size, settings);
                 }
                 py::array_t<float> out({image.height, image.width, 4});
                 std::memcpy(out.mutable_data(), image.rgba.data(), image.rgba.size() * sizeof(float));
                 return out;
             },
             py::arg("tf"), py::arg("view"), py::arg("size"), py::arg("settings"))
        .def("optimize", [](Session& s, const OptimizeRequest& request, py::object progress) {
                 PyProgress p(progress);
                 std::optional<OptimizeResult> out;
                 {
                     ProgressFn fn = p.fn();
                     py::gil_scoped_release release;
                     try {
                         out = s.optimize(request, fn);
                     } catch (const Cancelled&) {
                         py::gil_scoped_acquire gil;
                         p.rethrow();
                         throw;
                     }
                 }
                 return std::move(*out);
             },
             py::arg("request"), py::arg("progress") = py::none());
}
