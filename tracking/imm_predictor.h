// imm_predictor.h: interacting multiple models on the head's rotation: still, constant velocity, accel.
// Models: three Kalman filters on one state (rotation vector θ about an anchor, world rate ω, world
// angular acceleration α), each with its own motion: still (ω = α = 0, θ a random walk), constant velocity
// (white angular acceleration), constant acceleration (white jerk); mixed each report through a Markov
// chain over the modes (mode left at a rate per second), weighted by each filter's Gaussian likelihood
// of the orientation report. predict(t) is the mode-weighted mean of the three models' predicted turns.
// Ignores: the gyro, position (held). Duplicated or older reports are ignored.
// Source: Blom & Bar-Shalom, IEEE TAC 33(8), 1988; Bar-Shalom, Li, Kirubarajan 2001, §11.6; docs/models.md.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "sim/core/parameters.h"
#include "tracking/predictor.h"

namespace mtp::tracking {

struct ImmConfig {
  double switch_rate_per_s = 2.0;                 // r: each mode is left at rate r, to either other at r/2
  double still_noise_rad = deg_to_rad(0.1);       // σ_s: the still model's orientation walk, rad per √s
  double accel_noise_rad_s2 = deg_to_rad(300.0);  // σ_a: the CV model's white acceleration, rad/s² per √Hz
  double jerk_noise_rad_s3 = deg_to_rad(1e5);     // σ_j: the CA model's white jerk, rad/s³ per √Hz
  double orientation_noise_rad = deg_to_rad(0.05);  // σ_q of an orientation report
  Duration max_horizon = Duration::s(1);
};

enum class ImmMode { still, constant_velocity, constant_acceleration };

// Per report, Δt after the last (Bar-Shalom et al. §11.6.6): Π_ij = 1/3 + (δ_ij − 1/3)·exp(−3rΔt/2);
// c_j = Σ_i Π_ij μ_i, μ_i|j = Π_ij μ_i / c_j; mixed x0_j = Σ_i μ_i|j x_i, P0_j = Σ_i μ_i|j (P_i +
// (x_i − x0_j)(x_i − x0_j)ᵀ); each filter predicts by its F_j, Q_j and updates on the residual
// log(z ⊗ q_j⁻¹) (H = [I 0 0], R = σ_q² I, Joseph form); μ_j ∝ c_j N(r_j; 0, S_j); the anchor moves to z.
class ImmPredictor final : public Predictor {
 public:
  static constexpr int kModes = 3;
  static constexpr int kState = 9;  // θ, ω, α
  // Throws std::invalid_argument unless every noise and the switching rate are positive.
  explicit ImmPredictor(const ImmConfig& config);
  void observe(const TrackerReport& report) override;
  std::optional<Prediction> predict(TimePoint target) const override;
  std::string describe() const override;
  // The mode probabilities μ (still, constant velocity, constant acceleration), summing to 1.
  std::array<double, kModes> mode_probabilities() const { return mu_; }
  // The rate a mode's filter holds (world frame, rad/s).
  Vec3 angular_velocity(ImmMode mode) const;

 private:
  void first(const TrackerReport& report);

  ImmConfig config_;
  std::optional<TrackerReport> newest_;
  Quat anchor_;  // the newest report's orientation: each θ is about it
  std::array<std::array<double, kState>, kModes> x_{};
  std::array<std::array<double, kState * kState>, kModes> p_{};  // row-major
  std::array<double, kModes> mu_{1.0 / 3, 1.0 / 3, 1.0 / 3};
};

// The keys of kind = "imm", as read_imm reads them.
inline constexpr std::array<std::string_view, 6> kImmKeys{"max_horizon_ms",       "switch_rate_per_s",
                                                          "still_noise_deg",      "cv_accel_noise_deg_s2",
                                                          "ca_jerk_noise_deg_s3", "orientation_noise_deg"};
PredictorSetup read_imm(const Parameters& table);

}  // namespace mtp::tracking
