#include "tracking/adaptive_linear_predictor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace mtp::tracking {

namespace {
bool finite(const Quat& q) {
  return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}
}  // namespace

AdaptiveLinearPredictor::AdaptiveLinearPredictor(const AdaptiveLinearConfig& c) : config_(c) {
  if (c.order < 1 || c.order > kMaxOrder)
    throw std::invalid_argument("predictor: the order must be in [1, " + std::to_string(kMaxOrder) + "]");
  if (!(c.forgetting > 0 && c.forgetting <= 1))
    throw std::invalid_argument("predictor: the forgetting factor must be in (0, 1]");
  w_[0] = 1;
  for (int i = 0; i < c.order; ++i) p_[static_cast<std::size_t>(i * kMaxOrder + i)] = 1;
}

void AdaptiveLinearPredictor::fit(const Vec3& rate) {
  const int n = config_.order;
  if (rate_count_ >= n) {
    double norm = 0;
    for (int i = 0; i < n; ++i)
      norm += glm::dot(rates_[static_cast<std::size_t>(i)], rates_[static_cast<std::size_t>(i)]);
    norm = std::sqrt(norm);
    if (norm > 1e-300) {
      double trace = 0;
      for (int i = 0; i < n; ++i) trace += p_[static_cast<std::size_t>(i * kMaxOrder + i)];
      const double lambda = trace > kMaxTrace ? 1.0 : config_.forgetting;
      for (int axis = 0; axis < 3; ++axis) {
        std::array<double, kMaxOrder> x{}, px{};
        for (int i = 0; i < n; ++i)
          x[static_cast<std::size_t>(i)] = rates_[static_cast<std::size_t>(i)][axis] / norm;
        const double y = rate[axis] / norm;
        double xpx = 0, pred = 0;
        for (int i = 0; i < n; ++i) {
          double s = 0;
          for (int j = 0; j < n; ++j)
            s += p_[static_cast<std::size_t>(i * kMaxOrder + j)] * x[static_cast<std::size_t>(j)];
          px[static_cast<std::size_t>(i)] = s;
          xpx += x[static_cast<std::size_t>(i)] * s;
          pred += w_[static_cast<std::size_t>(i)] * x[static_cast<std::size_t>(i)];
        }
        const double denom = lambda + xpx, e = y - pred;
        for (int i = 0; i < n; ++i)
          w_[static_cast<std::size_t>(i)] += px[static_cast<std::size_t>(i)] / denom * e;
        // P ← (P − (P x)(P x)ᵀ / denom) / λ (P symmetric, so xᵀP = (P x)ᵀ)
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j) {
            double& pij = p_[static_cast<std::size_t>(i * kMaxOrder + j)];
            pij = (pij - px[static_cast<std::size_t>(i)] * px[static_cast<std::size_t>(j)] / denom) / lambda;
          }
      }
    }
  }
  for (int i = kMaxOrder - 1; i > 0; --i)
    rates_[static_cast<std::size_t>(i)] = rates_[static_cast<std::size_t>(i - 1)];
  rates_[0] = rate;
  rate_count_ = std::min(rate_count_ + 1, kMaxOrder);
}

void AdaptiveLinearPredictor::observe(const TrackerReport& r) {
  if (!finite(r.pose.orientation))
    throw std::invalid_argument("predictor: a report with a non-finite orientation");
  if (newest_ && r.sensor_time <= newest_->sensor_time) return;
  newest_ = r;
  newest_->pose.orientation = glm::normalize(r.pose.orientation);
  if (!anchor_) {
    anchor_ = newest_;
    return;
  }
  const Duration dt = r.sensor_time - anchor_->sensor_time;
  if (dt < kMinInterval) return;  // a near-duplicate: its rate would be mostly noise; wait for more time
  const double s = dt.seconds();
  const Vec3 rate =
      rotation_vector(newest_->pose.orientation * glm::conjugate(anchor_->pose.orientation)) / s;
  mean_dt_ = rate_count_ == 0 ? s : mean_dt_ + 0.05 * (s - mean_dt_);
  fit(rate);
  anchor_ = newest_;
}

std::optional<Prediction> AdaptiveLinearPredictor::predict(TimePoint target) const {
  if (!newest_) return std::nullopt;
  Prediction p;
  p.pose = newest_->pose;
  p.report_time = newest_->sensor_time;
  p.report_arrival = newest_->arrival;
  p.quality = target == newest_->sensor_time ? PoseQuality::exact : PoseQuality::extrapolated;
  if (rate_count_ == 0 || mean_dt_ <= 0) return p;
  const double h = std::clamp((target - newest_->sensor_time).seconds(), 0.0, config_.max_horizon.seconds());
  const int n = config_.order;
  // The regressor for the next step, newest first; rates not yet seen are the oldest seen.
  std::array<Vec3, kMaxOrder> x{};
  double cap = 0;
  for (int i = 0; i < n; ++i) {
    x[static_cast<std::size_t>(i)] = rates_[static_cast<std::size_t>(std::min(i, rate_count_ - 1))];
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
    const double dt = std::min(left, mean_dt_);
    turn += next * dt;
    left -= dt;
  }
  p.pose.orientation = glm::normalize(quat_from_rotation_vector(turn) * newest_->pose.orientation);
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
