#include "render/supersampling.h"

#include <stdexcept>

namespace mtp::render {

ColorImage downsample(const ColorImage& image, int factor) {
  if (factor < 1 || image.width % factor != 0 || image.height % factor != 0)
    throw std::invalid_argument("downsample: the factor must divide the image's width and height");
  ColorImage out(image.width / factor, image.height / factor);
  const int n = factor * factor;
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      int sum[4] = {0, 0, 0, 0};
      for (int dy = 0; dy < factor; ++dy)
        for (int dx = 0; dx < factor; ++dx) {
          const Rgba8 p = image.at(x * factor + dx, y * factor + dy);
          for (int c = 0; c < 4; ++c) sum[c] += p[c];
        }
      for (int c = 0; c < 4; ++c) out.at(x, y)[c] = static_cast<std::uint8_t>((sum[c] + n / 2) / n);
    }
  return out;
}

ColorImage render_supersampled(const Scene& scene, const Camera& camera, int factor,
                               const RasterOptions& options) {
  if (factor < 1) throw std::invalid_argument("render_supersampled: factor must be >= 1");
  const Projection& p = camera.projection;
  Camera big = camera;
  big.projection = Projection(p.fov(), p.width() * factor, p.height() * factor);
  return downsample(render_frame(scene, big, big.projection.width(), big.projection.height(), 1, options),
                    factor);
}

}  // namespace mtp::render
