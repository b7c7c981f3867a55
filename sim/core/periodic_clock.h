// periodic_clock.h: a clock that ticks at a rational period (a panel's vblanks, an IMU's samples).
//
// Models: tick n happens at t0 + round(n * period), computed from n in closed form with 128-bit
// integers, so tick 7 776 000 of a 90 Hz panel (24 h) is exact to the nanosecond. Never accumulates a
// rounded period. Ignores: clock drift and jitter (those belong to the device models that own a clock).
#pragma once

#include <cstdint>

#include "sim/core/rational.h"
#include "sim/core/time.h"

namespace mtp {

class PeriodicClock {
 public:
  PeriodicClock(TimePoint t0, Rational period);
  static PeriodicClock at_hz(double hz, TimePoint t0 = TimePoint::origin());

  // Inline: a panel or an IMU asks for several ticks per refresh or sample; the 64-bit path is a few
  // operations, the 128-bit one (far ticks, huge periods) is out of line.
  TimePoint tick(std::int64_t n) const {
    if (const auto v = times_rounded_64(n, q_, r_, period_.den, inv_den_)) [[likely]]
      return t0_ + Duration::ns(*v);
    return tick_wide(n);
  }
  // The largest n with tick(n) <= t.
  std::int64_t index_at_or_before(TimePoint t) const;
  // The smallest n with tick(n) >= t.
  std::int64_t index_at_or_after(TimePoint t) const;
  // The smallest n with tick(n) > t.
  std::int64_t index_after(TimePoint t) const { return index_at_or_before(t) + 1; }

  TimePoint origin() const { return t0_; }
  const Rational& period() const { return period_; }
  double period_seconds() const { return period_.value() * 1e-9; }

 private:
  TimePoint tick_wide(std::int64_t n) const;

  TimePoint t0_;
  Rational period_;
  // period = q + r/den and 1/den, kept for tick's 64-bit path (times_rounded_64 in rational.h).
  std::int64_t q_ = 0, r_ = 0;
  double inv_den_ = 1.0;
};

}  // namespace mtp
