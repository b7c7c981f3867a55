#include "render/photosphere.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>

#include "sim/core/pose.h"

namespace mtp::render {
namespace {

glm::vec4 texel(const ColorImage& image, int x, int row_from_top) {
  const Rgba8 p = image.at(x, image.height - 1 - row_from_top);
  return glm::vec4(p) / 255.0f;
}

// Bilinear at texel coordinates (x, y) (y down from the top row, texel centres at integer + 0.5): columns
// wrap (equirect longitude) or clamp (a cube face), rows clamp.
glm::vec4 bilinear(const ColorImage& image, double x, double y, bool wrap_columns) {
  const double fx = x - 0.5, fy = y - 0.5;
  const double x0f = std::floor(fx), y0f = std::floor(fy);
  const auto wx = static_cast<float>(fx - x0f), wy = static_cast<float>(fy - y0f);
  const int w = image.width, h = image.height;
  const auto column = [&](double c) {
    const int i = static_cast<int>(c);
    return wrap_columns ? ((i % w) + w) % w : std::clamp(i, 0, w - 1);
  };
  const int x0 = column(x0f), x1 = column(x0f + 1);
  const int y0 = std::clamp(static_cast<int>(y0f), 0, h - 1),
            y1 = std::clamp(static_cast<int>(y0f) + 1, 0, h - 1);
  const glm::vec4 top = glm::mix(texel(image, x0, y0), texel(image, x1, y0), wx);
  const glm::vec4 bottom = glm::mix(texel(image, x0, y1), texel(image, x1, y1), wx);
  return glm::mix(top, bottom, wy);
}

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  throw std::runtime_error(path.string() + ": " + what);
}

}  // namespace

glm::dvec2 equirect_uv(const glm::dvec3& d) {
  const double u = 0.5 + std::atan2(d.x, -d.z) / (2.0 * kPi);
  const double v = 0.5 - std::atan2(d.y, std::hypot(d.x, d.z)) / kPi;
  return {u, v};
}

glm::dvec3 equirect_direction(const glm::dvec2& uv) {
  const double lon = (uv.x - 0.5) * 2.0 * kPi, lat = (0.5 - uv.y) * kPi;
  return {std::cos(lat) * std::sin(lon), std::sin(lat), -std::cos(lat) * std::cos(lon)};
}

CubeUv cube_face_uv(const glm::dvec3& d) {
  const double ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
  int face;
  double sc, tc, ma;
  if (ax >= ay && ax >= az) {
    face = d.x >= 0 ? 0 : 1;
    ma = ax;
    sc = d.x >= 0 ? -d.z : d.z;
    tc = -d.y;
  } else if (ay >= az) {
    face = d.y >= 0 ? 2 : 3;
    ma = ay;
    sc = d.x;
    tc = d.y >= 0 ? d.z : -d.z;
  } else {
    face = d.z >= 0 ? 4 : 5;
    ma = az;
    sc = d.z >= 0 ? d.x : -d.x;
    tc = -d.y;
  }
  return {face, {0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0)}};
}

glm::dvec3 cube_direction(const CubeUv& at) {
  const double sc = 2.0 * at.st.x - 1.0, tc = 2.0 * at.st.y - 1.0;
  glm::dvec3 d;
  switch (at.face) {
    case 0:
      d = {1.0, -tc, -sc};
      break;
    case 1:
      d = {-1.0, -tc, sc};
      break;
    case 2:
      d = {sc, 1.0, tc};
      break;
    case 3:
      d = {sc, -1.0, -tc};
      break;
    case 4:
      d = {sc, -tc, 1.0};
      break;
    default:
      d = {-sc, -tc, -1.0};
      break;
  }
  return glm::normalize(d);
}

Photosphere::Photosphere(PhotosphereLayout layout, std::vector<ColorImage> images)
    : layout_(layout), images_(std::move(images)) {}

Photosphere Photosphere::equirect(ColorImage image) {
  if (image.width < 2 || image.height < 1)
    throw std::invalid_argument("an equirectangular photosphere needs at least 2 x 1 texels, has " +
                                std::to_string(image.width) + " x " + std::to_string(image.height));
  std::vector<ColorImage> images;
  images.push_back(std::move(image));
  return Photosphere(PhotosphereLayout::equirect, std::move(images));
}

Photosphere Photosphere::cube(std::array<ColorImage, 6> faces) {
  const int n = faces[0].width;
  for (const ColorImage& f : faces)
    if (f.width != n || f.height != n || n < 1)
      throw std::invalid_argument("a cube photosphere needs six square faces of one size: face " +
                                  std::to_string(&f - faces.data()) + " is " + std::to_string(f.width) +
                                  " x " + std::to_string(f.height) + ", face 0 " + std::to_string(n) +
                                  " wide");
  return Photosphere(PhotosphereLayout::cube, std::vector<ColorImage>(faces.begin(), faces.end()));
}

Photosphere Photosphere::cube_strip(const ColorImage& strip) {
  const int n = strip.height;
  if (n < 1 || strip.width != 6 * n)
    throw std::invalid_argument(
        "a cube photosphere's strip is six square faces side by side (width = 6 x "
        "height), is " +
        std::to_string(strip.width) + " x " + std::to_string(strip.height));
  std::array<ColorImage, 6> faces;
  for (int f = 0; f < 6; ++f) {
    faces[static_cast<std::size_t>(f)] = ColorImage(n, n);
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) faces[static_cast<std::size_t>(f)].at(x, y) = strip.at(f * n + x, y);
  }
  return cube(std::move(faces));
}

Photosphere Photosphere::load(const std::filesystem::path& path, PhotosphereLayout layout) {
  if (!std::filesystem::exists(path)) fail(path, "no such file");
  const ColorImage image = read_image(path);  // names the path on failure
  try {
    return layout == PhotosphereLayout::equirect ? equirect(image) : cube_strip(image);
  } catch (const std::invalid_argument& e) {
    fail(path, e.what());
  }
}

glm::vec4 Photosphere::sample(const glm::dvec3& direction) const {
  if (layout_ == PhotosphereLayout::equirect) {
    const ColorImage& img = images_[0];
    const glm::dvec2 uv = equirect_uv(direction);
    return bilinear(img, uv.x * img.width, uv.y * img.height, true);
  }
  const CubeUv at = cube_face_uv(direction);
  const ColorImage& face = images_[static_cast<std::size_t>(at.face)];
  return bilinear(face, at.st.x * face.width, at.st.y * face.height, false);
}

Rgba8 Photosphere::colour(const glm::dvec3& direction) const {
  const glm::vec4 c = sample(direction);
  const auto q = [](float v) { return static_cast<std::uint8_t>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f); };
  return Rgba8(q(c.r), q(c.g), q(c.b), 255);
}

std::size_t draw_photosphere(const Photosphere& photosphere, const Camera& camera, Framebuffer& fb,
                             int row_begin, int row_end) {
  // The framebuffer may be larger than the camera's image (supersampling): pixel centres are scaled to it.
  const double sx = double(camera.projection.width()) / fb.width();
  const double sy = double(camera.projection.height()) / fb.height();
  const int samples = fb.samples();
  std::size_t filled = 0;
  for (int y = std::max(row_begin, 0); y < std::min(row_end, fb.height()); ++y)
    for (int x = 0; x < fb.width(); ++x) {
      float* depth = fb.depth_at(x, y);
      bool any = false;
      for (int s = 0; s < samples; ++s) any = any || depth[s] >= 1.0f;
      if (!any) continue;
      ++filled;
      const Rgba8 c = photosphere.colour(camera.ray_direction({(x + 0.5) * sx, (y + 0.5) * sy}));
      Rgba8* colour = fb.colour_at(x, y);
      for (int s = 0; s < samples; ++s)
        if (depth[s] >= 1.0f) colour[s] = c;
    }
  return filled;
}

}  // namespace mtp::render
