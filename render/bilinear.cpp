#include "render/bilinear.h"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>
#include <glm/vec4.hpp>

namespace mtp::render {

namespace {

// Texel (x, y) under the border policy, as doubles; coordinates already far from overflow.
glm::dvec4 texel(const ColorImage& image, long long x, long long y, Border border) {
  if (border == Border::edge) {
    x = std::clamp<long long>(x, 0, image.width - 1);
    y = std::clamp<long long>(y, 0, image.height - 1);
  } else if (x < 0 || y < 0 || x >= image.width || y >= image.height) {
    return {0.0, 0.0, 0.0, 255.0};
  }
  return glm::dvec4(image.at(static_cast<int>(x), static_cast<int>(y)));
}

}  // namespace

Rgba8 sample_bilinear(const ColorImage& image, double x, double y, Border border) {
  // Far outside (or NaN): the border texel beyond the nearest edge, as the fixed-point kernel.
  const double limit_x = image.width + 1.0, limit_y = image.height + 1.0;
  double u = x - 0.5, v = y - 0.5;
  u = u > -2.0 ? std::min(u, limit_x) : -2.0;
  v = v > -2.0 ? std::min(v, limit_y) : -2.0;
  const double fu = std::floor(u), fv = std::floor(v);
  const auto x0 = static_cast<long long>(fu), y0 = static_cast<long long>(fv);
  const double ax = u - fu, ay = v - fv;
  const glm::dvec4 c =
      (1 - ay) * ((1 - ax) * texel(image, x0, y0, border) + ax * texel(image, x0 + 1, y0, border)) +
      ay * ((1 - ax) * texel(image, x0, y0 + 1, border) + ax * texel(image, x0 + 1, y0 + 1, border));
  return Rgba8(glm::round(glm::clamp(c, 0.0, 255.0)));
}

}  // namespace mtp::render
