// smoothing_predictors.h: predictors that filter the reports as they extrapolate them: double
// exponential smoothing (LaViola 2003) and an alpha-beta-gamma tracker, both on orientation.
//
// Double exponential smoothing (DESP; J. LaViola, "Double exponential smoothing: an alternative to
// Kalman filter-based predictive tracking", EGVE 2003), on quaternions: with smoothing factor α in (0, 1),
// per report S′ ← slerp(S′, q, α), S″ ← slerp(S″, S′, α), and the prediction τ report intervals ahead is
// slerp(S″, S′, 2 + ατ/(1 − α)) (the linear P = (2 + c)S′ − (1 + c)S″ written as an extrapolating slerp).
// τ = h / Δ with Δ the mean report interval (an exponential average of the intervals). In steady state it
// is exact on a constant turn about a fixed axis (a linear trend); the transient after a change decays as
// n·(1 − α)^n over n reports: settling_reports() states when that is below 1e-6.
// Alpha-beta-gamma: a fixed-gain tracker of orientation, rate and angular acceleration (world frame):
// predict over Δt, q⁻ = exp(ωΔt + aΔt²/2) q, ω⁻ = ω + aΔt; the residual r = log(z q⁻⁻¹) corrects
// q = exp(α r) q⁻, ω = ω⁻ + β r / Δt, a = a + 2γ r / Δt². Zero steady-state error on a uniformly
// accelerating turn about a fixed axis (a type-3 loop); the gains are stable for 0 < α, 0 < β, 0 < γ with
// β < 2(2 − α) − 4γ/β... in practice the critically damped family α = 1 − θ³, β = 1.5(1 − θ²)(1 − θ),
// γ = 0.5(1 − θ)³ of one parameter θ in (0, 1) (Kalata; `theta` here), which is what the config takes.
// Both take orientation only (a gyro is not used); positions are held. Duplicated or older reports are
// ignored; a non-finite report is an error. Ignores: position, noise models beyond the fixed gains.
#pragma once

#include <optional>
#include <string>

#include "tracking/predictor.h"

namespace mtp::tracking {

class DoubleExponentialPredictor final : public Predictor {
 public:
  // Throws std::invalid_argument unless 0 < alpha < 1.
  explicit DoubleExponentialPredictor(double alpha, Duration max_horizon = Duration::s(1));
  void observe(const TrackerReport& report) override;
  std::optional<Prediction> predict(TimePoint target) const override;
  std::string describe() const override;
  // Reports after which a step change's transient is below 1e-6 of its size.
  int settling_reports() const;

 private:
  double alpha_;
  Duration max_horizon_;
  std::optional<TrackerReport> newest_;
  Quat s1_, s2_;
  double mean_dt_ = 0;  // seconds
  int count_ = 0;
};

class AlphaBetaGammaPredictor final : public Predictor {
 public:
  // theta in (0, 1): the critically damped gains (see above); smaller is faster and noisier.
  explicit AlphaBetaGammaPredictor(double theta, Duration max_horizon = Duration::s(1));
  void observe(const TrackerReport& report) override;
  std::optional<Prediction> predict(TimePoint target) const override;
  std::string describe() const override;
  // Reports after which the loop's transient is below 1e-6 (θ^n·n² < 1e-6).
  int settling_reports() const;

 private:
  double theta_, a_, b_, g_;
  Duration max_horizon_;
  std::optional<TrackerReport> newest_;
  Quat q_;
  Vec3 omega_{0, 0, 0}, accel_{0, 0, 0};
  int count_ = 0;
};

}  // namespace mtp::tracking
