#include "tracking/angle_addition.h"

#include <stdexcept>

namespace mtp::tracking::detail {

namespace {
template <int N>
void add_scalar(const std::int64_t* dt_ns, std::size_t n, double half_speed, double s0, double c0, double* sh,
                double* ch) {
  for (std::size_t i = 0; i < n; ++i) {
    double s, c;
    sincos_series<N>(half_speed * (static_cast<double>(dt_ns[i]) * 1e-9), s, c);
    sh[i] = s0 * c + c0 * s;
    ch[i] = c0 * c - s0 * s;
  }
}
}  // namespace

void add_half_angles_scalar(int terms, const std::int64_t* dt_ns, std::size_t n, double half_speed, double s0,
                            double c0, double* sh, double* ch) {
  if (terms == kTinyTerms) return add_scalar<kTinyTerms>(dt_ns, n, half_speed, s0, c0, sh, ch);
  if (terms == kSmallTerms) return add_scalar<kSmallTerms>(dt_ns, n, half_speed, s0, c0, sh, ch);
  throw std::invalid_argument("add_half_angles: terms must be kTinyTerms or kSmallTerms");
}

}  // namespace mtp::tracking::detail
