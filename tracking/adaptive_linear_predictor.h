// adaptive_linear_predictor.h: online adaptive linear prediction of the head's angular velocity.
// Models: the world-frame rate between reports, ω_k, predicted one report interval ahead as a linear
// combination of the last `order` rates, ω̂_{k+1} = Σ w_i ω_{k−i} (the three axes sharing w), its
// weights fitted as the head moves by recursive least squares with exponential forgetting λ (memory
// 1 / (1 − λ) rates); the prediction iterates that at the mean interval over the horizon and turns the
// newest report by the summed rates. It fits each user as they move: no training set.
// Ignores: noise models (the fit's residual is not used), position (held), the gyro.
// Source: Haykin, Adaptive Filter Theory, 4th ed. 2002, §9 (exponentially weighted RLS); docs/models.md.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "sim/core/parameters.h"
#include "tracking/predictor.h"
#include "tracking/rate_history.h"

namespace mtp::tracking {

struct AdaptiveLinearConfig {
  int order = 4;             // rates in the regressor, 1 to kMaxOrder
  double forgetting = 0.99;  // λ in (0, 1]: the weight of a rate k samples old is λ^k
  Duration max_horizon = Duration::s(1);
};

// Per new rate sample (tracking/rate_history.h: a report at least 0.5 ms after the last rate's end):
//   x = (ω_{k−1}, …, ω_{k−p}) per axis, normalised with ω_k by s = ‖x‖ (the fit is homogeneous, so
//   its weights are those of the raw rates, and P sees inputs of unit size); k = P x / (λ + xᵀ P x),
//   w ← w + k (ω_k − wᵀ x), P ← (P − k xᵀ P) / λ, the division skipped while trace P > kMaxTrace
//   (covariance wind-up while the head turns about one axis or is still). w starts at (1, 0, …): constant
//   velocity, kept exactly on a constant turn (every residual is 0). Iterated ω̂ are held to at most
//   1.25 × the largest rate in the regressor, so an unstable fit cannot diverge; after kMaxSteps steps the
//   last ω̂ is held.
class AdaptiveLinearPredictor final : public Predictor {
 public:
  static constexpr int kMaxOrder = RateHistory::kMax - 1;  // one more rate is the fit's target
  static constexpr int kMaxSteps = 4096;
  static constexpr double kMaxTrace = 1e4;
  // Throws std::invalid_argument for an order outside [1, kMaxOrder] or λ outside (0, 1].
  explicit AdaptiveLinearPredictor(const AdaptiveLinearConfig& config);
  void observe(const TrackerReport& report) override;
  std::optional<Prediction> predict(TimePoint target) const override;
  std::string describe() const override;
  // The current weights, newest rate first (for tests).
  std::array<double, kMaxOrder> weights() const { return w_; }

 private:
  void fit();

  AdaptiveLinearConfig config_;
  RateHistory history_;
  std::array<double, kMaxOrder> w_{};
  std::array<double, kMaxOrder * kMaxOrder> p_{};  // row-major
};

// The keys of kind = "adaptive_linear", as read_adaptive_linear reads them.
inline constexpr std::array<std::string_view, 3> kAdaptiveLinearKeys{"order", "forgetting", "max_horizon_ms"};
PredictorSetup read_adaptive_linear(const Parameters& table);

}  // namespace mtp::tracking
