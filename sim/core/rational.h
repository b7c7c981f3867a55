// rational.h: an exact rational number of nanoseconds, for periods that are not whole nanoseconds.
//
// Models: a 90 Hz refresh period is 100000000/9 ns, a 59.94 Hz one 1001000000/60000 ns. Kept exact so
// that tick n of a periodic clock is computed once from n (see periodic_clock.h), never accumulated.
// Frequencies are given in decimal and taken at a resolution of one microhertz, which represents every
// rate a config can name (90, 72, 59.94, 1000, 0.5) exactly. Ignores: irrational rates.
#pragma once

#include <cstdint>
#include <numeric>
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

}  // namespace mtp
