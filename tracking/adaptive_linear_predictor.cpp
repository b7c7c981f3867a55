#include "tracking/adaptive_linear_predictor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace mtp::tracking {

AdaptiveLinearPredictor::AdaptiveLinearPredictor(const AdaptiveLinearConfig& c) : config_(c) {
  if (c.order < 1 || c.order > kMaxOrder)
    throw std::invalid_argument("predictor: the order must be in [1, " + std::to_string(kMaxOrder) + "]");
  if (!(c.forgetting > 0 && c.forgetting <= 1))
    throw std::invalid_argument("predictor: the forgetting factor must be in (0, 1]");
  w_[0] = 1;
  for (int i = 0; i < c.order; ++i) p_[static_cast<std::size_t>(i * kMaxOrder + i)] = 1;
}

void AdaptiveLinearPredictor::fit() {
  const int n = config_.order;
  if (history_.count() < n + 1) return;
  const auto at = [](int i) { return static_cast<std::size_t>(i); };
  double norm = 0;
  for (int i = 1; i <= n; ++i) norm += glm::dot(history_.rate(i), history_.rate(i));
  norm = std::sqrt(norm);
  if (!(norm > 1e-300)) return;  // a still head: nothing to fit
  double trace = 0;
  for (int i = 0; i < n; ++i) trace += p_[at(i * kMaxOrder + i)];
  const double lambda = trace > kMaxTrace ? 1.0 : config_.forgetting;
  for (int axis = 0; axis < 3; ++axis) {
    std::array<double, kMaxOrder> x{}, px{};
    for (int i = 0; i < n; ++i) x[at(i)] = history_.rate(i + 1)[axis] / norm;
    const double y = history_.rate(0)[axis] / norm;
    double xpx = 0, pred = 0;
    for (int i = 0; i < n; ++i) {
      double s = 0;
      for (int j = 0; j < n; ++j) s += p_[at(i * kMaxOrder + j)] * x[at(j)];
      px[at(i)] = s;
      xpx += x[at(i)] * s;
      pred += w_[at(i)] * x[at(i)];
    }
    const double denom = lambda + xpx, e = y - pred;
    for (int i = 0; i < n; ++i) w_[at(i)] += px[at(i)] / denom * e;
    // P ← (P − (P x)(P x)ᵀ / denom) / λ (P symmetric, so xᵀP = (P x)ᵀ)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        double& pij = p_[at(i * kMaxOrder + j)];
        pij = (pij - px[at(i)] * px[at(j)] / denom) / lambda;
      }
  }
}

void AdaptiveLinearPredictor::observe(const TrackerReport& r) {
  if (history_.observe(r)) fit();
}

std::optional<Prediction> AdaptiveLinearPredictor::predict(TimePoint target) const {
  const auto& newest = history_.newest();
  if (!newest) return std::nullopt;
  Prediction p;
  p.pose = newest->pose;
  p.report_time = newest->sensor_time;
  p.report_arrival = newest->arrival;
  p.quality = target == newest->sensor_time ? PoseQuality::exact : PoseQuality::extrapolated;
  const int count = history_.count();
  const double mean_dt = history_.mean_interval();
  if (count == 0 || mean_dt <= 0) return p;
  const double h = std::clamp((target - newest->sensor_time).seconds(), 0.0, config_.max_horizon.seconds());
  const int n = config_.order;
  // The regressor for the next step, newest first; rates not yet seen are the oldest seen.
  std::array<Vec3, kMaxOrder> x{};
  double cap = 0;
  for (int i = 0; i < n; ++i) {
    x[static_cast<std::size_t>(i)] = history_.rate(std::min(i, count - 1));
    cap = std::max(cap, static_cast<double>(glm::length(x[static_cast<std::size_t>(i)])));
  }
  cap *= 1.25;
  Vec3 turn(0), next = x[0];
  double left = h;
  for (int step = 0; left > 0; ++step) {
    if (step < kMaxSteps) {
      next = Vec3(0);
      for (int i = 0; i < n; ++i) next += w_[static_cast<std::size_t>(i)] * x[static_cast<std::size_t>(i)];
      const double speed = glm::length(next);
      if (!(speed <= cap)) next = speed > 0 && std::isfinite(speed) ? next * (cap / speed) : x[0];
      for (int i = n - 1; i > 0; --i) x[static_cast<std::size_t>(i)] = x[static_cast<std::size_t>(i - 1)];
      x[0] = next;
    } else {
      turn += next * left;  // the last ω̂ held for the rest
      break;
    }
    const double dt = std::min(left, mean_dt);
    turn += next * dt;
    left -= dt;
  }
  p.pose.orientation = glm::normalize(quat_from_rotation_vector(turn) * newest->pose.orientation);
  p.horizon = Duration::from_seconds(h);
  p.quality = PoseQuality::predicted;
  return p;
}

std::string AdaptiveLinearPredictor::describe() const {
  char buf[160];
  std::snprintf(buf, sizeof buf, "adaptive linear prediction of the rate (RLS), order %d, forgetting %g",
                config_.order, config_.forgetting);
  return buf;
}

PredictorSetup read_adaptive_linear(const Parameters& t) {
  AdaptiveLinearConfig c;
  c.order = static_cast<int>(t.get_int("order", c.order, Range::closed(1, AdaptiveLinearPredictor::kMaxOrder),
                                       "rates in the regressor (the last `order` report-to-report rates)"));
  c.forgetting = t.get_double("forgetting", c.forgetting, Range{0.0, 1.0, true, false},
                              "RLS forgetting factor λ, in (0, 1]: the fit's memory is 1 / (1 − λ) rates");
  c.max_horizon = t.get_ms("max_horizon_ms", 1000.0, Range::closed(0, 1e4), "the longest horizon");
  return {[c] { return std::make_unique<AdaptiveLinearPredictor>(c); }};
}

}  // namespace mtp::tracking
