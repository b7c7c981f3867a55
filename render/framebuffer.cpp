#include "render/framebuffer.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace mtp::render {

Framebuffer::Framebuffer(int width, int height, int samples)
    : width_(width), height_(height), samples_(samples) {
  if (samples != 1 && samples != 4) throw std::invalid_argument("Framebuffer: samples must be 1 or 4");
  if (width < 1 || height < 1 || width > 8192 || height > 8192)
    throw std::invalid_argument("Framebuffer: width and height must be in [1, 8192]");
  const std::size_t n = static_cast<std::size_t>(width) * height * samples;
  colour_.resize(n);
  depth_.resize(n);
  block_columns_ = (width + kDepthBlockSize - 1) / kDepthBlockSize;
  block_rows_ = (height + kDepthBlockSize - 1) / kDepthBlockSize;
  block_depth_.resize(static_cast<std::size_t>(block_columns_) * block_rows_);
}

void Framebuffer::clear(Rgba8 colour, float depth) {
  // As 32-bit words: std::fill over a 4-byte struct stores byte by byte.
  std::uint32_t word;
  std::memcpy(&word, &colour, sizeof word);
  static_assert(sizeof(Rgba8) == sizeof word);
  std::uint32_t* w = reinterpret_cast<std::uint32_t*>(colour_.data());
  std::fill(w, w + colour_.size(), word);
  std::fill(depth_.begin(), depth_.end(), depth);
  std::fill(block_depth_.begin(), block_depth_.end(), depth);
}

void Framebuffer::refresh_block_depth(int bx, int by) {
  const int x0 = bx * kDepthBlockSize, y0 = by * kDepthBlockSize;
  const int x1 = std::min(width_, x0 + kDepthBlockSize), y1 = std::min(height_, y0 + kDepthBlockSize);
  float farthest = std::numeric_limits<float>::lowest();
  for (int y = y0; y < y1; ++y) {
    const float* d = &depth_[index(x0, y)];
    const float* end = d + static_cast<std::ptrdiff_t>(x1 - x0) * samples_;
    for (; d != end; ++d) farthest = std::max(farthest, *d);
  }
  block_depth_[static_cast<std::size_t>(by) * block_columns_ + bx] = farthest;
}

ColorImage Framebuffer::resolve() const {
  ColorImage out(width_, height_);
  resolve_into(out);
  return out;
}

void Framebuffer::resolve_into(ColorImage& out) const {
  if (out.width != width_ || out.height != height_) throw std::invalid_argument("resolve_into: size differs");
  if (samples_ == 1) {
    std::copy(colour_.begin(), colour_.end(), out.pixels.begin());
    return;
  }
  const std::size_t n = static_cast<std::size_t>(width_) * height_;
  for (std::size_t i = 0; i < n; ++i) {
    const Rgba8* s = &colour_[i * 4];
    Rgba8 r;
    for (int c = 0; c < 4; ++c)
      r[c] = static_cast<std::uint8_t>((int(s[0][c]) + s[1][c] + s[2][c] + s[3][c] + 2) / 4);
    out.pixels[i] = r;
  }
}

DepthImage Framebuffer::depth_image() const {
  DepthImage d{width_, height_, std::vector<float>(static_cast<std::size_t>(width_) * height_)};
  for (std::size_t i = 0; i < d.depth.size(); ++i)
    d.depth[i] = depth_[i * static_cast<std::size_t>(samples_)];
  return d;
}

}  // namespace mtp::render
