#include "render/texture.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mtp::render {
namespace {

glm::vec4 unpack(std::uint32_t t) {
  return glm::vec4(float(t & 0xff), float((t >> 8) & 0xff), float((t >> 16) & 0xff), float(t >> 24)) *
         (1.0f / 255.0f);
}

MipLevel half(const MipLevel& a) {
  MipLevel b;
  b.width = std::max(1, a.width / 2);
  b.height = std::max(1, a.height / 2);
  b.texels.resize(static_cast<std::size_t>(b.width) * b.height);
  for (int y = 0; y < b.height; ++y)
    for (int x = 0; x < b.width; ++x) {
      const int x0 = std::min(2 * x, a.width - 1), x1 = std::min(2 * x + 1, a.width - 1);
      const int y0 = std::min(2 * y, a.height - 1), y1 = std::min(2 * y + 1, a.height - 1);
      const std::uint32_t t[4] = {
          a.texels[std::size_t(y0) * a.width + x0], a.texels[std::size_t(y0) * a.width + x1],
          a.texels[std::size_t(y1) * a.width + x0], a.texels[std::size_t(y1) * a.width + x1]};
      std::uint32_t out = 0;
      for (int c = 0; c < 4; ++c) {
        std::uint32_t sum = 0;
        for (auto v : t) sum += (v >> (8 * c)) & 0xff;
        out |= ((sum + 2) / 4) << (8 * c);
      }
      b.texels[std::size_t(y) * b.width + x] = out;
    }
  return b;
}

int wrap(int i, int n) {
  const int r = i % n;
  return r < 0 ? r + n : r;
}

}  // namespace

Texture::Texture(int width, int height, std::vector<std::uint32_t> texels) {
  if (width <= 0 || height <= 0 || texels.size() != static_cast<std::size_t>(width) * height)
    throw std::invalid_argument("Texture: texels must hold width × height values");
  levels_.push_back(MipLevel{width, height, std::move(texels)});
  while (levels_.back().width > 1 || levels_.back().height > 1) levels_.push_back(half(levels_.back()));
}

glm::vec4 Texture::bilinear(int level_index, glm::vec2 uv) const {
  const MipLevel& l = levels_[static_cast<std::size_t>(level_index)];
  const float x = uv.x * float(l.width) - 0.5f, y = uv.y * float(l.height) - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y);
  const float ax = x - fx, ay = y - fy;
  // Reduce the integer part before converting, so huge coordinates stay in int range.
  const int ix = wrap(static_cast<int>(std::fmod(fx, float(l.width))), l.width);
  const int iy = wrap(static_cast<int>(std::fmod(fy, float(l.height))), l.height);
  const int ix1 = ix + 1 == l.width ? 0 : ix + 1, iy1 = iy + 1 == l.height ? 0 : iy + 1;
  const auto at = [&](int xx, int yy) { return unpack(l.texels[std::size_t(yy) * l.width + xx]); };
  const glm::vec4 top = at(ix, iy) * (1 - ax) + at(ix1, iy) * ax;
  const glm::vec4 bottom = at(ix, iy1) * (1 - ax) + at(ix1, iy1) * ax;
  return top * (1 - ay) + bottom * ay;
}

glm::vec4 Texture::trilinear(glm::vec2 uv, float lod_value) const {
  if (!(lod_value > 0.0f)) return bilinear(0, uv);  // magnification (and NaN): level 0
  const float max_level = float(levels_.size() - 1);
  if (lod_value >= max_level) return bilinear(static_cast<int>(max_level), uv);
  const int d1 = static_cast<int>(std::floor(lod_value));
  const float f = lod_value - float(d1);
  return bilinear(d1, uv) * (1 - f) + bilinear(d1 + 1, uv) * f;
}

float Texture::lod(glm::vec2 duv_dx, glm::vec2 duv_dy) const {
  const float w = float(levels_[0].width), h = float(levels_[0].height);
  // sqrt(a² + b²) rather than hypot: the SIMD shader repeats these operations lane by lane (texels per
  // pixel never come near float's overflow, which is all hypot guards against).
  const float ax = duv_dx.x * w, ay = duv_dx.y * h, bx = duv_dy.x * w, by = duv_dy.y * h;
  const float rx = std::sqrt(ax * ax + ay * ay), ry = std::sqrt(bx * bx + by * by);
  return lod_log2(std::max(rx, ry));
}

Texture benchmark_texture() {
  constexpr int n = 1024;
  std::vector<std::uint32_t> t(std::size_t(n) * n);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const unsigned c = ((x >> 6) ^ (y >> 6)) & 1;
      const std::uint32_t r = c ? 255 : 64, g = std::uint32_t(x) >> 2, b = std::uint32_t(y) >> 2;
      t[std::size_t(y) * n + x] = r | (g << 8) | (b << 16) | (255u << 24);
    }
  return Texture(n, n, std::move(t));
}

Texture texture_of(const ColorImage& image) {
  std::vector<std::uint32_t> texels(image.pixels.size());
  for (std::size_t i = 0; i < texels.size(); ++i) {
    const Rgba8 p = image.pixels[i];
    texels[i] =
        std::uint32_t{p.r} | std::uint32_t{p.g} << 8 | std::uint32_t{p.b} << 16 | std::uint32_t{p.a} << 24;
  }
  return Texture(image.width, image.height, std::move(texels));
}

Texture read_texture(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path.string() + ": no such file");
  return texture_of(read_image(path));
}

}  // namespace mtp::render
