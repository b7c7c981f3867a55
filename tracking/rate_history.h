// rate_history.h: the recent world-frame rates between reports, as the learning predictors see them.
// Models: ω = log(q_new·q_anchor⁻¹)/Δt from the report the last rate ended at (the anchor) to the newest,
// taken once Δt ≥ kMinInterval (a near-duplicate report updates the newest pose and waits: its rate
// would be mostly noise), the newest kMax kept newest first, with an exponential mean of their intervals.
// Duplicated or older reports are ignored; a non-finite report is an error.
// Ignores: the gyro (the reports' orientations only).
// Source: docs/models.md, "Adaptive linear prediction of the rate (RLS)".
#pragma once

#include <array>
#include <optional>

#include "tracking/tracker.h"

namespace mtp::tracking {

class RateHistory {
 public:
  static constexpr int kMax = 17;
  static constexpr Duration kMinInterval = Duration::us(500);
  // True when the report added a rate (rate(0) is it). Throws std::invalid_argument for a non-finite one.
  bool observe(const TrackerReport& report);
  const std::optional<TrackerReport>& newest() const { return newest_; }
  const Vec3& rate(int i) const { return rates_[static_cast<std::size_t>(i)]; }  // rad/s, 0 the newest
  int count() const { return count_; }                                           // at most kMax
  double mean_interval() const { return mean_dt_; }                              // seconds

 private:
  std::optional<TrackerReport> newest_, anchor_;
  std::array<Vec3, kMax> rates_{};
  int count_ = 0;
  double mean_dt_ = 0;
};

}  // namespace mtp::tracking
