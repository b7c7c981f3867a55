// rational.h: an exact rational number of nanoseconds, for periods that are not whole nanoseconds.
//
// Models: a 90 Hz refresh period is 100000000/9 ns, a 59.94 Hz one 1001000000/60000 ns. Kept exact so
// that tick n of a periodic clock is computed once from n (see periodic_clock.h), never accumulated.
// Frequencies are given in decimal and taken at a resolution of one microhertz, which represents every
// rate a config can name (90, 72, 59.94, 1000, 0.5) exactly. Ignores: irrational rates.
#pragma once

#include <cstdint>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>

namespace mtp {

struct Rational {
  std::int64_t num = 0;  // numerator, ns
  std::int64_t den = 1;  // denominator, > 0

  // Reduced to lowest terms with a positive denominator; throws std::invalid_argument on den == 0.
  static Rational make(std::int64_t num, std::int64_t den);
  // The period of a frequency: 1e9/hz ns, hz rounded to the nearest microhertz. Throws
  // std::invalid_argument unless 1e-6 <= hz <= 1e9.
  static Rational period_of_hz(double hz);

  double value() const { return static_cast<double>(num) / static_cast<double>(den); }
  double frequency_hz() const { return 1e9 * static_cast<double>(den) / static_cast<double>(num); }
  // n * this, rounded half up to an integer (exact, through 128-bit arithmetic); throws
  // std::overflow_error when the result leaves the int64 range (always checked: it costs one compare).
  std::int64_t times_rounded(std::int64_t n) const;
  // floor(x / this) for an integer x, exact.
  std::int64_t floor_div(std::int64_t x) const;
  friend bool operator==(const Rational&, const Rational&) = default;
};

std::string to_string(const Rational& r);

// round(n·(q + r/den)) half up in 64 bits for n >= 0, 0 <= r < den, where no step overflows (nullopt
// otherwise: the caller takes the 128-bit path): n·q + pq + (1 where 2·pr >= den), with n·r = pq·den + pr.
// inv_den is 1/den: where n·r < 2^52 its double quotient is off by at most one and the remainder
// corrects it, so no 64-bit divide is needed. Rational::times_rounded's and PeriodicClock::tick's
// common path (the clock keeps q, r and 1/den of its period).
inline std::optional<std::int64_t> times_rounded_64(std::int64_t n, std::int64_t q, std::int64_t r,
                                                    std::int64_t den, double inv_den) {
  std::int64_t whole = 0, part = 0, sum = 0;
  if (n < 0 || __builtin_mul_overflow(n, q, &whole) || __builtin_mul_overflow(n, r, &part))
    return std::nullopt;
  std::int64_t pq = 0, pr = part;  // part = pq·den + pr, 0 <= pr < den
  if (part >= den) {
    if (part < (std::int64_t{1} << 52)) {
      pq = static_cast<std::int64_t>(static_cast<double>(part) * inv_den);
      pr = part - pq * den;
      if (pr < 0)
        --pq, pr += den;
      else if (pr >= den)
        ++pq, pr -= den;
    } else {
      pq = part / den, pr = part % den;
    }
  }
  if (__builtin_add_overflow(whole, pq + (pr >= den - pr ? 1 : 0), &sum)) return std::nullopt;
  return sum;
}

}  // namespace mtp
