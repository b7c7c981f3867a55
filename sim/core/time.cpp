#include "sim/core/time.h"

#include <cstdio>

namespace mtp {

namespace detail {
void time_overflow(const char* op) {
  throw std::overflow_error(std::string("mtpsim: 64-bit nanosecond time overflow in operator") + op);
}
}  // namespace detail

Duration Duration::from_seconds(double s) {
  const double ns = std::round(s * 1e9);
  if (!std::isfinite(ns) || ns >= 9.2e18 || ns <= -9.2e18)
    throw std::range_error("mtpsim: duration of " + std::to_string(s) + " s is outside the 64-bit ns range");
  return Duration(static_cast<std::int64_t>(ns));
}

std::string to_string(Duration d) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.6f ms", d.millis());
  return buf;
}

std::string to_string(TimePoint t) {
  char buf[48];
  const std::int64_t n = t.ns_since_origin();
  const std::int64_t s = n / 1'000'000'000, f = n % 1'000'000'000;
  std::snprintf(buf, sizeof buf, "%s%lld.%09lld s", n < 0 ? "-" : "", static_cast<long long>(s < 0 ? -s : s),
                static_cast<long long>(f < 0 ? -f : f));
  return buf;
}

}  // namespace mtp
