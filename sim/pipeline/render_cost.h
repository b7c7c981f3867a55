// render_cost.h: how long the application takes to render a frame, as the pipeline's render-cost stage.
// Models: the CPU+GPU time of each application frame (or beam-racing slice), drawn per frame: fixed;
// normal or log-normal, truncated below at `min`; a normal body with a share of long frames; an empirical
// distribution of real frame times from a CSV, drawn with replacement or replayed in order; or a rasterizer
// cost model's prediction (render/cost_model.h), so experiments needing timing but no pixels draw nothing.
// Every draw comes from the experiment's "render_cost" random stream, so a run is reproducible from its seed.
// Ignores: correlation between consecutive frames (except in replayed sequences), GPU contention.
// Source: docs/models.md, "The render cost model".
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "render/cost_model.h"
#include "sim/core/random.h"
#include "sim/core/time.h"

namespace mtp::sim {

class RenderCost {
 public:
  virtual ~RenderCost() = default;
  // The render time of application frame `frame` (0, 1, 2, ... in start order); always >= 1 µs.
  virtual Duration frame_time(std::int64_t frame) = 0;
  // The mean render time (for the pacer's first estimate and for reports).
  virtual Duration mean() const = 0;
  virtual std::string describe() const = 0;
};

inline constexpr Duration kMinRenderTime = Duration::us(1);

class FixedRenderCost final : public RenderCost {
 public:
  explicit FixedRenderCost(Duration t) : t_(t) {}
  Duration frame_time(std::int64_t) override { return t_; }
  Duration mean() const override { return t_; }
  std::string describe() const override;

 private:
  Duration t_;
};

enum class RenderCostDistribution { normal, log_normal };

// The render cost stages ([render_cost] kind; their names and factories: render_cost_registry.h).
enum class RenderCostKind { fixed, normal, log_normal, mixture, empirical, raster_model };

// Normal with the given mean and standard deviation, or log-normal with that mean and standard deviation
// (of the time itself, not of its logarithm); draws below `min` are redrawn (truncation, not clamping,
// so no probability mass piles up at the bound; at most 64 tries, then `min`).
class RandomRenderCost final : public RenderCost {
 public:
  // Throws std::invalid_argument unless mean > min >= 1 µs and sd >= 0.
  RandomRenderCost(RenderCostDistribution kind, Duration mean, Duration sd, Duration min,
                   RandomStream stream);
  Duration frame_time(std::int64_t frame) override;
  Duration mean() const override { return mean_; }
  std::string describe() const override;

 private:
  RenderCostDistribution kind_;
  Duration mean_, sd_, min_;
  double mu_ = 0, sigma_ = 0;  // of the logarithm (log-normal)
  RandomStream stream_;
};

// A mixture of two normals: with probability long_share a long frame (mean long_mean, σ long_sd), else
// a body frame (mean body_mean, σ body_sd), the body's mean set so the whole has mean `mean`; draws under
// 1 µs are redrawn. The CDF is (1 − p)·Φ((t − μ_b)/σ_b) + p·Φ((t − μ_l)/σ_l) (less the tiny mass under
// 1 µs, renormalised), its quantiles found by bisection (quantile()).
struct RenderTimeMixture {
  Duration mean, body_sd, long_mean, long_sd;
  double long_share = 0;
  // The body's mean: (mean − p·long_mean) / (1 − p).
  Duration body_mean() const;
  double cdf(Duration t) const;       // of the untruncated mixture
  Duration quantile(double q) const;  // of the mixture truncated at 1 µs, 0 < q < 1
};

class MixtureRenderCost final : public RenderCost {
 public:
  // Throws std::invalid_argument unless 0 <= long_share < 1, the σs >= 0 and the body's mean >= 1 µs.
  MixtureRenderCost(RenderTimeMixture m, RandomStream stream);
  Duration frame_time(std::int64_t frame) override;
  Duration mean() const override { return m_.mean; }
  std::string describe() const override;

 private:
  RenderTimeMixture m_;
  RandomStream stream_;
};

// Frame times read from a file: one number per line in milliseconds, or a CSV whose header names the
// column (`column`); '#' comments and blank lines are skipped.
struct EmpiricalFrameTimes {
  std::vector<Duration> times;
  std::filesystem::path file;
};
// Throws std::runtime_error naming the file, the line and the problem (not a number, not positive,
// no rows, the column absent).
EmpiricalFrameTimes read_frame_times(const std::filesystem::path& file, const std::string& column);

class EmpiricalRenderCost final : public RenderCost {
 public:
  // sequence: replay in order, cycling; otherwise draw with replacement.
  EmpiricalRenderCost(EmpiricalFrameTimes times, bool sequence, RandomStream stream);
  Duration frame_time(std::int64_t frame) override;
  Duration mean() const override { return mean_; }
  std::string describe() const override;

 private:
  EmpiricalFrameTimes data_;
  bool sequence_;
  Duration mean_;
  RandomStream stream_;
};

// What the application draws each frame, as the cost model sees it: one eye's image, `images` times.
struct RasterCostScene {
  render::FrameFeatures eye;
  int images = 2;  // per frame: one per eye
};

// The model's prediction for the scene (per eye image × images), drawn nothing; with jitter σ > 0 each
// frame is multiplied by a log-normal factor of mean 1 whose logarithm has standard deviation σ.
class RasterModelRenderCost final : public RenderCost {
 public:
  // Throws std::invalid_argument when the model has no coefficients for the scene's thread count, the
  // prediction is under 1 µs, images < 1 or jitter < 0.
  RasterModelRenderCost(std::shared_ptr<const render::CostModel> model, RasterCostScene scene, double jitter,
                        RandomStream stream, std::string model_name = {});
  Duration frame_time(std::int64_t frame) override;
  Duration mean() const override { return mean_; }
  std::string describe() const override;

 private:
  std::shared_ptr<const render::CostModel> model_;
  RasterCostScene scene_;
  double jitter_;
  Duration mean_;
  RandomStream stream_;
  std::string name_;
};

}  // namespace mtp::sim
