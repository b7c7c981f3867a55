#include "sim/core/periodic_clock.h"

#include <stdexcept>

namespace mtp {

PeriodicClock::PeriodicClock(TimePoint t0, Rational period) : t0_(t0), period_(period) {
  if (period_.num <= 0 || period_.den <= 0) throw std::invalid_argument("mtpsim: a clock period must be positive");
  q_ = period_.num / period_.den;
  r_ = period_.num % period_.den;
  inv_den_ = 1.0 / static_cast<double>(period_.den);
}

PeriodicClock PeriodicClock::at_hz(double hz, TimePoint t0) { return PeriodicClock(t0, Rational::period_of_hz(hz)); }

TimePoint PeriodicClock::tick(std::int64_t n) const {
  // n >= 0 without overflow: n·r = pq·den + pr, and round half up of pr/den is 1 where 2·pr >= den,
  // exactly Rational::times_rounded's floor((2·n·num + den) / (2·den)).
  std::int64_t whole = 0, part = 0, sum = 0;
  if (n >= 0 && !__builtin_mul_overflow(n, q_, &whole) && !__builtin_mul_overflow(n, r_, &part)) {
    const std::int64_t den = period_.den;
    std::int64_t pq = 0, pr = part;  // part = pq·den + pr, 0 <= pr < den
    if (part >= den) {
      if (part < (std::int64_t{1} << 52)) {
        // A double's quotient is off by at most one here; the remainder corrects it (no 64-bit divide).
        pq = static_cast<std::int64_t>(static_cast<double>(part) * inv_den_);
        pr = part - pq * den;
        if (pr < 0)
          --pq, pr += den;
        else if (pr >= den)
          ++pq, pr -= den;
      } else {
        pq = part / den, pr = part % den;
      }
    }
    if (!__builtin_add_overflow(whole, pq + (pr >= den - pr ? 1 : 0), &sum)) return t0_ + Duration::ns(sum);
  }
  return t0_ + Duration::ns(period_.times_rounded(n));
}

std::int64_t PeriodicClock::index_at_or_before(TimePoint t) const {
  // Estimate with exact floor division, then step over the at most one-off effect of rounding.
  std::int64_t n = period_.floor_div((t - t0_).count_ns());
  while (tick(n) > t) --n;
  while (tick(n + 1) <= t) ++n;
  return n;
}

std::int64_t PeriodicClock::index_at_or_after(TimePoint t) const {
  const std::int64_t n = index_at_or_before(t);
  return tick(n) == t ? n : n + 1;
}

}  // namespace mtp
