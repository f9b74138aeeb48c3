// Fills the histogram-file metadata from a volume, settings and the ray grid.
#include "render/histogram_run.hpp"

#include "render/view_geometry.hpp"

namespace vh {

HistogramRun make_histogram_run(const Volume& volume, const HistogramSettings& settings, std::pair<double, double> range,
                                const std::string& device, const std::string& tf_source,
                                std::vector<ViewHistogram> views) {
    HistogramRun run;
    const View first = views.empty() ? View{} : views.front().view;
    const ViewGeometry g = make_view_geometry(volume, first, settings.step, settings.ray_spacing);
    run.volume_path = volume.path;
    run.dims = volume.dims;
    run.spacing = volume.spacing;
    run.voxel_type = to_string(volume.type);
    run.range = range;
    run.settings = settings;
    run.settings.range = range;
    run.image_width = g.width;
    run.image_height = g.height;
    run.samples_per_ray = g.samples_per_ray;
    run.device = device;
    run.tf_source = tf_source;
    run.views = std::move(views);
    return run;
}

}  // namespace vh
