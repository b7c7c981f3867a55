// angle_addition.h: the sine and cosine of many angles close to a first one, by angle addition.
//
// Models: a constant turn's half angle at many nearby times (the photon times of a refresh's measured
// lines): h_i = h0 + d_i with d_i = ω/2 · (t_i − t_0), where sin h0 and cos h0 are taken once and
// sin d_i, cos d_i come from their Taylor series in Horner form (no range reduction), so that a batch
// costs one sin and cos plus a few multiplies per time. N terms: 3 (to x^7 and x^8) for |d| <= 1/64
// rad, 8 (to x^17 and x^18) for |d| <= 1/2 rad; the first term left out is below 1e-20 and 2e-23
// there, far under an ulp. The SIMD path (Google Highway, chosen at run time) repeats the scalar
// loop's double operations in order without FMA, so both give the same bits. Ignores: wider spans
// (the caller takes sin and cos per time there).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace mtp::tracking::detail {

// 1/n!, computed once in double.
constexpr double inv_factorial(int n) {
  return n <= 1 ? 1.0 : inv_factorial(n - 1) / n;
}
// The series' coefficients: (−1)^k/(2k+1)! for the sine, (−1)^k/(2k)! for the cosine.
template <int N>
struct SinCosSeries {
  static constexpr std::array<double, N> sin = [] {
    std::array<double, N> c{};
    for (int k = 1; k <= N; ++k) c[k - 1] = (k % 2 ? -1 : 1) * inv_factorial(2 * k + 1);
    return c;
  }();
  static constexpr std::array<double, N + 1> cos = [] {
    std::array<double, N + 1> c{};
    for (int k = 1; k <= N + 1; ++k) c[k - 1] = (k % 2 ? -1 : 1) * inv_factorial(2 * k);
    return c;
  }();
};

constexpr double kSmallAngle = 0.5, kTinyAngle = 1.0 / 64;
constexpr int kSmallTerms = 8, kTinyTerms = 3;

// sin and cos of x from N terms of their series.
template <int N>
void sincos_series(double x, double& s, double& c) {
  using S = SinCosSeries<N>;
  const double x2 = x * x;
  double ps = S::sin[N - 1], pc = S::cos[N];
  for (int k = N - 2; k >= 0; --k) ps = S::sin[k] + x2 * ps;
  for (int k = N - 1; k >= 0; --k) pc = S::cos[k] + x2 * pc;
  s = x + x * x2 * ps;
  c = 1 + x2 * pc;
}

// For i < n: d = half_speed · (dt_ns[i] · 1e-9 s), sh[i] = sin(h0 + d) = s0·cos d + c0·sin d and
// ch[i] = cos(h0 + d) = c0·cos d − s0·sin d, with N = `terms` (kTinyTerms or kSmallTerms). SIMD where
// the CPU has AVX2 or better.
void add_half_angles(int terms, const std::int64_t* dt_ns, std::size_t n, double half_speed, double s0,
                     double c0, double* sh, double* ch);
void add_half_angles_scalar(int terms, const std::int64_t* dt_ns, std::size_t n, double half_speed, double s0,
                            double c0, double* sh, double* ch);

}  // namespace mtp::tracking::detail
