// Double-precision CPU volume renderer: the oracle the OpenCL render kernel is tested against.
#pragma once
#include "image/image.hpp"
#include "render/render_settings.hpp"

namespace vh {

// Front-to-back emission-absorption compositing over the samples: C = Σ T_k ã_k c_k + T_final · background.
// Row 0 of the image is the top (+v up), column 0 the left (-u).
RgbImage cpu_render(const Volume& volume, const TransferFunction& tf, const RenderSettings& settings, const View& view,
                    int threads = 2);

}  // namespace vh
