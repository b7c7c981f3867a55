#include "tracking/mlp_predictor.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "tracking/mlp_predictor_weights.h"

namespace mtp::tracking {

namespace {
constexpr int kIn = 2 * 3 * mlp::kRates;
using W1 = Eigen::Matrix<double, mlp::kHidden, kIn, Eigen::RowMajor>;
using W2 = Eigen::Matrix<double, 3, mlp::kHidden, Eigen::RowMajor>;
const Eigen::Map<const W1> kW1(&mlp::kW1[0][0]);
const Eigen::Map<const W2> kW2(&mlp::kW2[0][0]);
}  // namespace

MlpPredictor::MlpPredictor(Duration max_horizon) : max_horizon_(max_horizon) {}

Vec3 MlpPredictor::mean_rate(const Vec3* rates, double h_s) {
  Eigen::Matrix<double, kIn, 1> x;
  const double to_units = rad_to_deg(1.0) / mlp::kRateScale,
               hs = std::min(h_s, mlp::kFitHorizon) / mlp::kHorizonScale;
  for (int i = 0; i < mlp::kRates; ++i)
    for (int a = 0; a < 3; ++a) {
      x(3 * i + a) = rates[i][a] * to_units;
      x(3 * mlp::kRates + 3 * i + a) = rates[i][a] * to_units * hs;
    }
  const Eigen::Matrix<double, mlp::kHidden, 1> hidden = (kW1 * x).array().tanh().matrix();
  const Eigen::Vector3d c = kW2 * hidden / to_units;  // rad/s
  return rates[0] + Vec3(c(0), c(1), c(2));
}

std::optional<Prediction> MlpPredictor::predict(TimePoint target) const {
  const auto& newest = history_.newest();
  if (!newest) return std::nullopt;
  Prediction p;
  p.pose = newest->pose;
  p.report_time = newest->sensor_time;
  p.report_arrival = newest->arrival;
  p.quality = target == newest->sensor_time ? PoseQuality::exact : PoseQuality::extrapolated;
  if (history_.count() == 0) return p;
  const double h = std::clamp((target - newest->sensor_time).seconds(), 0.0, max_horizon_.seconds());
  Vec3 rate = history_.rate(0);
  if (history_.count() >= mlp::kRates) {
    std::array<Vec3, mlp::kRates> r;
    for (int i = 0; i < mlp::kRates; ++i) r[static_cast<std::size_t>(i)] = history_.rate(i);
    rate = mean_rate(r.data(), h);
  }
  p.pose.orientation = glm::normalize(quat_from_rotation_vector(rate * h) * newest->pose.orientation);
  p.horizon = Duration::from_seconds(h);
  p.quality = PoseQuality::predicted;
  return p;
}

std::string MlpPredictor::describe() const {
  return "learned predictor: an MLP (" + std::to_string(mlp::kRates) + " rates, " +
         std::to_string(mlp::kHidden) + " tanh units) correcting constant velocity";
}

PredictorSetup read_mlp(const Parameters& t) {
  const Duration max_h = t.get_ms("max_horizon_ms", 1000.0, Range::closed(0, 1e4), "the longest horizon");
  return {[max_h] { return std::make_unique<MlpPredictor>(max_h); }};
}

}  // namespace mtp::tracking
