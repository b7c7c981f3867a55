#include "render/photosphere.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "render/bilinear.h"
#include "sim/core/pose.h"

namespace mtp::render {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  throw std::runtime_error(path.string() + ": " + what);
}

}  // namespace

glm::dvec2 equirect_uv(const glm::dvec3& d) {
  const double u = 0.5 + std::atan2(d.x, -d.z) / (2.0 * kPi);
  const double v = 0.5 - std::atan2(d.y, std::sqrt(d.x * d.x + d.z * d.z)) / kPi;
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

Photosphere Photosphere::equirect(const ColorImage& image) {
  const int w = image.width, h = image.height;
  if (w < 2 || h < 1 || w > kMaxPhotosphereSide || h > kMaxPhotosphereSide)
    throw std::invalid_argument("an equirectangular photosphere has 2 x 1 to " +
                                std::to_string(kMaxPhotosphereSide) + " x " +
                                std::to_string(kMaxPhotosphereSide) + " texels, this one " +
                                std::to_string(w) + " x " + std::to_string(h));
  ColorImage padded(w + 2, h);
  for (int y = 0; y < h; ++y) {
    padded.at(0, y) = image.at(w - 1, y);
    for (int x = 0; x < w; ++x) padded.at(x + 1, y) = image.at(x, y);
    padded.at(w + 1, y) = image.at(0, y);
  }
  std::vector<ColorImage> images;
  images.push_back(std::move(padded));
  return Photosphere(PhotosphereLayout::equirect, std::move(images));
}

Photosphere Photosphere::cube(std::array<ColorImage, 6> faces) {
  const int n = faces[0].width;
  for (const ColorImage& f : faces)
    if (f.width != n || f.height != n || n < 1 || n > kMaxPhotosphereSide)
      throw std::invalid_argument("a cube photosphere needs six square faces of one size, up to " +
                                  std::to_string(kMaxPhotosphereSide) + " texels a side: face " +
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

ColorImage Photosphere::image(int i) const {
  const ColorImage& stored = images_[static_cast<std::size_t>(i)];
  if (layout_ == PhotosphereLayout::cube) return stored;
  ColorImage out(stored.width - 2, stored.height);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) out.at(x, y) = stored.at(x + 1, y);
  return out;
}

int Photosphere::locate(const glm::dvec3& direction, double& x, double& y) const {
  if (layout_ == PhotosphereLayout::equirect) {
    const ColorImage& img = images_[0];
    const glm::dvec2 uv = equirect_uv(direction);
    x = uv.x * (img.width - 2) + 1.0;  // past the wrapped column on the left
    y = (1.0 - uv.y) * img.height;
    return 0;
  }
  const CubeUv at = cube_face_uv(direction);
  const int n = images_[static_cast<std::size_t>(at.face)].width;
  x = at.st.x * n;
  y = (1.0 - at.st.y) * n;
  return at.face;
}

Rgba8 Photosphere::sample(const glm::dvec3& direction) const {
  double x, y;
  const int i = locate(direction, x, y);
  return sample_bilinear(images_[static_cast<std::size_t>(i)], x, y, Border::edge);
}

Rgba8 Photosphere::colour(const glm::dvec3& direction) const {
  double x, y;
  const int i = locate(direction, x, y);
  const std::uint32_t t = fetch_bilinear(images_[static_cast<std::size_t>(i)], static_cast<float>(x),
                                         static_cast<float>(y), Border::edge);
  Rgba8 c;
  std::memcpy(&c, &t, sizeof c);
  return c;
}

PixelDirections::PixelDirections(const Camera& camera, int width, int height) {
  const Projection& p = camera.projection;
  const glm::dmat3 r(camera.world_from_eye);
  const double tl = p.tan_left(), td = p.tan_down();
  const double tr = tl + p.width() / p.pixels_per_tan_x(), tu = td + p.height() / p.pixels_per_tan_y();
  corner_ = r * glm::dvec3(tl, td, -1.0);
  step_x_ = r * glm::dvec3((tr - tl) / width, 0.0, 0.0);
  step_y_ = r * glm::dvec3(0.0, (tu - td) / height, 0.0);
}

std::size_t draw_photosphere(const Photosphere& photosphere, const Camera& camera, Framebuffer& fb,
                             int row_begin, int row_end) {
  const PixelDirections rays(camera, fb.width(), fb.height());
  const int samples = fb.samples();
  std::size_t filled = 0;
  for (int y = std::max(row_begin, 0); y < std::min(row_end, fb.height()); ++y)
    for (int x = 0; x < fb.width(); ++x) {
      const float* depth = fb.depth_at(x, y);
      bool any = false;
      for (int s = 0; s < samples; ++s) any = any || depth[s] >= 1.0f;
      if (!any) continue;
      ++filled;
      const Rgba8 c = photosphere.colour(rays.at(x, y));
      Rgba8* colour = fb.colour_at(x, y);
      for (int s = 0; s < samples; ++s)
        if (depth[s] >= 1.0f) colour[s] = c;
    }
  return filled;
}

}  // namespace mtp::render
