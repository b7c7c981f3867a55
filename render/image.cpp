#include "render/image.h"

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <stdexcept>

#include <OpenImageIO/imageio.h>

namespace mtp::render {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  throw std::runtime_error(path.string() + ": " + what);
}

template <class T>
void write_rows(const std::filesystem::path& path, int w, int h, int channels, OIIO::TypeDesc type,
                const std::vector<T>& bottom_up, std::size_t values_per_pixel) {
  auto out = OIIO::ImageOutput::create(path.string());
  if (!out) fail(path, "cannot write: " + OIIO::geterror());
  OIIO::ImageSpec spec(w, h, channels, type);
  spec.attribute("oiio:UnassociatedAlpha", 1);  // RGBA8 as given: no (un)premultiplying
  // No wall-clock date in the file (OpenImageIO's EXR writer stamps capDate otherwise): the same image
  // gives the same bytes.
  spec.attribute("DateTime", "");
  if (!out->open(path.string(), spec)) fail(path, "cannot write: " + out->geterror());
  // Start at the last (top) row and step backwards: the file's row 0 is the top.
  const auto stride = static_cast<OIIO::stride_t>(sizeof(T) * values_per_pixel * static_cast<std::size_t>(w));
  const T* top = bottom_up.data() + static_cast<std::size_t>(h - 1) * w * values_per_pixel;
  if (!out->write_image(type, top, OIIO::AutoStride, -stride)) fail(path, "cannot write: " + out->geterror());
  if (!out->close()) fail(path, "cannot write: " + out->geterror());
}

}  // namespace

void write_image(const std::filesystem::path& path, const ColorImage& image) {
  write_rows(path, image.width, image.height, 4, OIIO::TypeDesc::UINT8, image.pixels, 1);
}

void write_depth(const std::filesystem::path& path, const DepthImage& image) {
  write_rows(path, image.width, image.height, 1, OIIO::TypeDesc::FLOAT, image.depth, 1);
}

ColorImage read_image(const std::filesystem::path& path) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path.string(), &config);
  if (!in) fail(path, "cannot read: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.nchannels < 3)
    fail(path, "needs RGB or RGBA, has " + std::to_string(spec.nchannels) + " channels");
  ColorImage img(spec.width, spec.height);
  std::vector<std::uint8_t> rows(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, rows.data()))
    fail(path, "cannot read: " + in->geterror());
  const auto nc = static_cast<std::size_t>(spec.nchannels);
  for (int y = 0; y < spec.height; ++y)
    for (int x = 0; x < spec.width; ++x) {
      const std::uint8_t* p = &rows[(static_cast<std::size_t>(spec.height - 1 - y) * spec.width + x) * nc];
      img.at(x, y) = Rgba8(p[0], p[1], p[2], nc >= 4 ? p[3] : 255);
    }
  return img;
}

DepthImage read_depth(const std::filesystem::path& path) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) fail(path, "cannot read: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  DepthImage img{spec.width, spec.height, {}};
  std::vector<float> rows(static_cast<std::size_t>(spec.width) * spec.height);
  if (!in->read_image(0, 0, 0, 1, OIIO::TypeDesc::FLOAT, rows.data()))
    fail(path, "cannot read: " + in->geterror());
  img.depth.resize(rows.size());
  for (int y = 0; y < spec.height; ++y)
    std::copy_n(&rows[static_cast<std::size_t>(spec.height - 1 - y) * spec.width], spec.width,
                &img.depth[static_cast<std::size_t>(y) * spec.width]);
  return img;
}

CheckValues check_values(const ColorImage& image, Rgba8 clear) {
  CheckValues v;
  std::size_t covered = 0;
  double r = 0, g = 0, b = 0;
  for (const Rgba8& p : image.pixels) {
    const bool differs = std::abs(int(p.r) - clear.r) > 1 || std::abs(int(p.g) - clear.g) > 1 ||
                         std::abs(int(p.b) - clear.b) > 1 || std::abs(int(p.a) - clear.a) > 1;
    covered += differs;
    r += p.r;
    g += p.g;
    b += p.b;
  }
  const double n = static_cast<double>(image.pixels.size());
  if (n == 0) return v;
  v.coverage = double(covered) / n;
  v.mean_r = r / n;
  v.mean_g = g / n;
  v.mean_b = b / n;
  return v;
}

namespace {
int rgb_difference(const Rgba8& a, const Rgba8& b) {
  return std::max({std::abs(int(a.r) - b.r), std::abs(int(a.g) - b.g), std::abs(int(a.b) - b.b)});
}
void check_sizes(const ColorImage& a, const ColorImage& b, const std::vector<bool>* mask) {
  if (a.width != b.width || a.height != b.height) throw std::invalid_argument("images differ in size");
  if (mask && mask->size() != a.pixels.size()) throw std::invalid_argument("mask differs in size");
}
}  // namespace

std::size_t count_differing(const ColorImage& a, const ColorImage& b, int tolerance,
                            const std::vector<bool>* mask) {
  check_sizes(a, b, mask);
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    if ((!mask || (*mask)[i]) && rgb_difference(a.pixels[i], b.pixels[i]) > tolerance) ++n;
  return n;
}

int max_difference(const ColorImage& a, const ColorImage& b, const std::vector<bool>* mask) {
  check_sizes(a, b, mask);
  int m = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    if (!mask || (*mask)[i]) m = std::max(m, rgb_difference(a.pixels[i], b.pixels[i]));
  return m;
}

double mean_abs_difference(const ColorImage& a, const ColorImage& b) {
  check_sizes(a, b, nullptr);
  if (a.pixels.empty()) return 0.0;
  std::uint64_t sum = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c)
      sum += static_cast<std::uint64_t>(std::abs(int(a.pixels[i][c]) - int(b.pixels[i][c])));
  return double(sum) / (3.0 * double(a.pixels.size()));
}

}  // namespace mtp::render
