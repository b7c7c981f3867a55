#include "sim/pipeline/render_cost.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sim/core/input_file.h"

namespace mtp::sim {

namespace {
std::string ms(Duration d) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%g ms", d.millis());
  return buf;
}
std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
  return s.substr(i);
}
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}
}  // namespace

std::string FixedRenderCost::describe() const {
  return "fixed " + ms(t_);
}

RandomRenderCost::RandomRenderCost(RenderCostDistribution kind, Duration mean, Duration sd, Duration min,
                                   RandomStream stream)
    : kind_(kind), mean_(mean), sd_(sd), min_(min), stream_(stream) {
  if (min < kMinRenderTime) throw std::invalid_argument("render cost: min must be at least 1 µs");
  if (mean <= min) throw std::invalid_argument("render cost: the mean must be above min");
  if (sd < Duration::zero()) throw std::invalid_argument("render cost: the standard deviation must be >= 0");
  if (kind == RenderCostDistribution::log_normal) {
    const double m = mean.seconds(), s = sd.seconds();
    sigma_ = std::sqrt(std::log1p((s * s) / (m * m)));
    mu_ = std::log(m) - 0.5 * sigma_ * sigma_;
  }
}

Duration RandomRenderCost::frame_time(std::int64_t) {
  for (int i = 0; i < 64; ++i) {
    const double z = stream_.normal();
    const double s = kind_ == RenderCostDistribution::normal ? mean_.seconds() + sd_.seconds() * z
                                                             : std::exp(mu_ + sigma_ * z);
    if (s >= min_.seconds() && s < 1e6) return Duration::from_seconds(s);
  }
  return min_;
}

std::string RandomRenderCost::describe() const {
  return std::string(kind_ == RenderCostDistribution::normal ? "normal" : "log-normal") + ", mean " +
         ms(mean_) + ", sd " + ms(sd_) + ", at least " + ms(min_);
}

Duration RenderTimeMixture::body_mean() const {
  return Duration::from_seconds((mean.seconds() - long_share * long_mean.seconds()) / (1.0 - long_share));
}

double RenderTimeMixture::cdf(Duration t) const {
  const auto phi = [](double x, double mu, double sigma) {
    if (sigma <= 0) return x >= mu ? 1.0 : 0.0;
    return 0.5 * std::erfc(-(x - mu) / (sigma * std::sqrt(2.0)));
  };
  const double x = t.seconds();
  return (1.0 - long_share) * phi(x, body_mean().seconds(), body_sd.seconds()) +
         long_share * phi(x, long_mean.seconds(), long_sd.seconds());
}

Duration RenderTimeMixture::quantile(double q) const {
  const double below = cdf(kMinRenderTime);
  const double want = below + q * (1.0 - below);
  double lo = kMinRenderTime.seconds(), hi = std::max(body_mean(), long_mean).seconds() + 1.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (cdf(Duration::from_seconds(mid)) < want ? lo : hi) = mid;
  }
  return Duration::from_seconds(0.5 * (lo + hi));
}

MixtureRenderCost::MixtureRenderCost(RenderTimeMixture m, RandomStream stream) : m_(m), stream_(stream) {
  if (!(m.long_share >= 0 && m.long_share < 1))
    throw std::invalid_argument("render cost: long_share must be in [0, 1)");
  if (m.body_sd < Duration::zero() || m.long_sd < Duration::zero())
    throw std::invalid_argument("render cost: the standard deviations must be >= 0");
  if (m.body_mean() < kMinRenderTime)
    throw std::invalid_argument(
        "render cost: the body's mean ((mean - long_share x long_ms) / (1 - long_share) = " +
        ms(m.body_mean()) + ") must be at least 1 µs");
}

Duration MixtureRenderCost::frame_time(std::int64_t) {
  const bool long_frame = stream_.uniform() < m_.long_share;
  const double mu = long_frame ? m_.long_mean.seconds() : m_.body_mean().seconds();
  const double sigma = long_frame ? m_.long_sd.seconds() : m_.body_sd.seconds();
  for (int i = 0; i < 64; ++i) {
    const double s = mu + sigma * stream_.normal();
    if (s >= kMinRenderTime.seconds() && s < 1e6) return Duration::from_seconds(s);
  }
  return kMinRenderTime;
}

std::string MixtureRenderCost::describe() const {
  char share[32];
  std::snprintf(share, sizeof share, "%g", m_.long_share);
  return "mixture, mean " + ms(m_.mean) + ": body " + ms(m_.body_mean()) + " sd " + ms(m_.body_sd) + ", " +
         share + " of frames long, " + ms(m_.long_mean) + " sd " + ms(m_.long_sd);
}

EmpiricalFrameTimes read_frame_times(const std::filesystem::path& file, const std::string& column) {
  if (const std::string why = regular_file_problem(file); !why.empty())
    throw std::runtime_error(file.string() + ": " + why);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot open the file");
  EmpiricalFrameTimes out;
  out.file = file;
  std::string line;
  int line_no = 0;
  int col = column.empty() ? 0 : -1;
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(file.string() + ":" + std::to_string(line_no) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (line.size() > 65536) fail("a line longer than 64 KiB");
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> cells = split(line);
    if (col < 0) {  // the header
      for (std::size_t i = 0; i < cells.size(); ++i)
        if (cells[i] == column) col = static_cast<int>(i);
      if (col < 0) fail("the header has no column '" + column + "' (it has: " + line + ")");
      continue;
    }
    if (static_cast<std::size_t>(col) >= cells.size()) fail("no field " + std::to_string(col + 1));
    const std::string& c = cells[static_cast<std::size_t>(col)];
    double v = 0;
    const auto [p, ec] = std::from_chars(c.data(), c.data() + c.size(), v);
    if (ec != std::errc() || p != c.data() + c.size()) {
      if (out.times.empty() && column.empty())
        fail("'" + c + "' is not a frame time in ms (a file with a header needs [render_cost] column)");
      fail("'" + c + "' is not a frame time in ms");
    }
    if (!(v >= 1e-3 && v <= 1e6)) fail("frame time " + c + " ms is outside [0.001, 1e6] ms");
    if (out.times.size() >= 10'000'000) fail("more than 10 million frame times");
    out.times.push_back(Duration::from_seconds(v * 1e-3));
  }
  if (in.bad()) throw std::runtime_error(file.string() + ": read error");
  if (out.times.empty()) throw std::runtime_error(file.string() + ": no frame times in the file");
  return out;
}

EmpiricalRenderCost::EmpiricalRenderCost(EmpiricalFrameTimes times, bool sequence, RandomStream stream)
    : data_(std::move(times)), sequence_(sequence), stream_(stream) {
  if (data_.times.empty()) throw std::invalid_argument("render cost: no frame times");
  long double sum = 0;
  for (Duration d : data_.times) sum += static_cast<long double>(d.count_ns());
  mean_ =
      Duration::ns(static_cast<std::int64_t>(std::llround(static_cast<double>(sum / data_.times.size()))));
}

Duration EmpiricalRenderCost::frame_time(std::int64_t frame) {
  const std::size_t n = data_.times.size();
  if (sequence_) return data_.times[static_cast<std::size_t>(frame) % n];
  return data_.times[static_cast<std::size_t>(stream_.below(n))];
}

std::string EmpiricalRenderCost::describe() const {
  return std::string(sequence_ ? "replayed in order" : "drawn with replacement") + " from " +
         std::to_string(data_.times.size()) + " frame times in " + data_.file.filename().string() +
         " (mean " + ms(mean_) + ")";
}

RasterModelRenderCost::RasterModelRenderCost(std::shared_ptr<const render::CostModel> model,
                                             RasterCostScene scene, double jitter, RandomStream stream,
                                             std::string model_name)
    : model_(std::move(model)),
      scene_(scene),
      jitter_(jitter),
      stream_(stream),
      name_(std::move(model_name)) {
  if (!model_) throw std::invalid_argument("render cost: no cost model");
  if (scene_.images < 1) throw std::invalid_argument("render cost: at least one image per frame");
  if (!(jitter_ >= 0)) throw std::invalid_argument("render cost: the jitter must be >= 0");
  const double ms_per_frame = model_->predict(scene_.eye) * scene_.images;
  if (!(ms_per_frame >= kMinRenderTime.millis()) || ms_per_frame > 1e6)
    throw std::invalid_argument("render cost: the model predicts " + std::to_string(ms_per_frame) +
                                " ms per frame, outside [0.001, 1e6] ms");
  mean_ = Duration::from_seconds(ms_per_frame * 1e-3);
}

Duration RasterModelRenderCost::frame_time(std::int64_t) {
  if (jitter_ == 0) return mean_;
  const double factor = std::exp(jitter_ * stream_.normal() - 0.5 * jitter_ * jitter_);
  return std::max(kMinRenderTime, Duration::from_seconds(mean_.seconds() * factor));
}

std::string RasterModelRenderCost::describe() const {
  const render::FrameFeatures& f = scene_.eye;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%g triangles, %g of %g pixels covered, %dx, %s, %d thread(s), %d image(s)",
                f.triangles, f.fragments, f.pixels, f.samples, f.textured ? "textured" : "untextured",
                f.threads, scene_.images);
  std::string s = "raster cost model" + (name_.empty() ? std::string() : " " + name_) + ": " + buf + ": " +
                  ms(mean_) + " per frame";
  if (jitter_ > 0) {
    std::snprintf(buf, sizeof buf, ", log-normal jitter σ %g", jitter_);
    s += buf;
  }
  return s;
}

}  // namespace mtp::sim
