// mlp_predictor.h: a small learned predictor, a multilayer perceptron over the recent rates.
// Models: from the last kRates world-frame rates between reports ω_i (tracking/rate_history.h) and the
// horizon h (at most the longest fitted), x = (ω_i / S, (h / H)·ω_i / S); the mean rate over h is
// ω_0 + S·W2·tanh(W1·x), no biases: odd in the rates (a still head is held) and bounded by S·Σ|W2|. Weights
// fitted offline on ../shared/traces/train only (scripts/fit_mlp_predictor.py, mlp_predictor_weights.h);
// constant velocity until kRates rates. Inference on Eigen.
// Ignores: the gyro, position (held), recordings unlike the training set's (60 Hz, seated 360° video).
// Source: docs/models.md, "A learned predictor (MLP)"; after Aykut et al. 2019 (learned head motion).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "sim/core/parameters.h"
#include "tracking/predictor.h"
#include "tracking/rate_history.h"

namespace mtp::tracking {

class MlpPredictor final : public Predictor {
 public:
  explicit MlpPredictor(Duration max_horizon = Duration::s(1));
  void observe(const TrackerReport& report) override { history_.observe(report); }
  std::optional<Prediction> predict(TimePoint target) const override;
  std::string describe() const override;
  // The mean rate over `h_s` seconds ahead that the network gives for `rates` (rad/s, newest first).
  static Vec3 mean_rate(const Vec3* rates, double h_s);

 private:
  Duration max_horizon_;
  RateHistory history_;
};

inline constexpr std::array<std::string_view, 1> kMlpKeys{"max_horizon_ms"};
PredictorSetup read_mlp(const Parameters& table);

}  // namespace mtp::tracking
