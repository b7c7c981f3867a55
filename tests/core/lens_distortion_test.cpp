#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <string>

#include "sim/core/lens_distortion.h"

using namespace mtp;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

constexpr double kR0_1080 = 807.2174;  // scene-spec.md §7: R0 at 1080x1200, pixels
constexpr int kSweep = 2001;           // radii per sweep of [0, 1]

// The largest |inverse(f(r)) − r| over r in [0, r_max], normalised units.
template <class Inverse>
double round_trip_error(const RadialPolynomial& f, double r_max, Inverse inverse) {
  double worst = 0;
  for (int i = 0; i < kSweep; ++i) {
    const double r = r_max * i / (kSweep - 1);
    worst = std::max(worst, std::abs(inverse(f(r)) - r));
  }
  return worst;
}

// The smallest positive root s = r² of 1 + 3c1·s + 5c2·s² = 0, as a radius (c3 = 0), or -1 if none.
double closed_form_fold(double c1, double c2) {
  if (c2 == 0) return c1 < 0 ? std::sqrt(-1.0 / (3 * c1)) : -1;
  const double disc = 9 * c1 * c1 - 20 * c2;
  if (disc < 0) return -1;
  const double a = (-3 * c1 - std::sqrt(disc)) / (10 * c2), b = (-3 * c1 + std::sqrt(disc)) / (10 * c2);
  double s = -1;
  for (const double v : {a, b})
    if (v > 0 && (s < 0 || v < s)) s = v;
  return s < 0 ? -1 : std::sqrt(s);
}

std::string six_digits(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

TEST_CASE("The spec's lens normalises r to 1 at the image corners with R0 the half-diagonal", "[core]") {
  const LensDistortion lens = spec_lens(1080, 1200);
  CHECK_THAT(lens.r0, WithinAbs(kR0_1080, 1e-4));
  CHECK_THAT(spec_lens(2160, 2160).r0, WithinAbs(1527.3506, 1e-4));
  CHECK(lens.centre == glm::dvec2(540.0, 600.0));
  // The corner pixel (0, 0) at r = 1 samples the rendered image at f(1) = 1 + c1 + c2 times as far out.
  for (int k = 0; k < 3; ++k) {
    const glm::dvec2 q = lens.rendered_from_screen({0.0, 0.0}, k);
    const double scale = 1.0 + kSpecChannels[k].c1 + kSpecChannels[k].c2;
    CHECK_THAT(q.x, WithinAbs(540.0 - 540.0 * scale, 1e-9));
    CHECK_THAT(q.y, WithinAbs(600.0 - 600.0 * scale, 1e-9));
  }
  // A per-eye offset moves the centre, where nothing moves.
  const LensDistortion shifted = spec_lens(1080, 1200, {-31.5, 0.0});
  CHECK(shifted.rendered_from_screen({508.5, 600.0}, 2) == glm::dvec2(508.5, 600.0));
}

TEST_CASE("The closed-form inverse of eq. 7.17 reproduces the model notes' checked value", "[core]") {
  const RadialPolynomial f{0.2, 0.2, 0.0};
  CHECK_THAT(f(0.5), WithinAbs(0.53125, 1e-15));
  CHECK_THAT(inverse_closed_form(f, 0.53125), WithinAbs(0.50005, 5e-6));
  CHECK_THROWS_AS(inverse_closed_form(RadialPolynomial{0.2, 0.2, 0.01}, 0.5), std::invalid_argument);
}

TEST_CASE("The closed-form inverse is accurate for small coefficients and its error grows with them",
          "[core]") {
  // Its error is of second order in the coefficients or higher: a tenth of them gives a hundredth or less.
  const RadialPolynomial small{0.02, 0.02, 0.0}, spec{0.2, 0.2, 0.0};
  const auto closed = [](const RadialPolynomial& f) {
    return [&f](double r_d) { return inverse_closed_form(f, r_d); };
  };
  const double e_small = round_trip_error(small, 1.0, closed(small)),
               e_spec = round_trip_error(spec, 1.0, closed(spec));
  INFO("largest error over r in [0, 1] at 1080x1200: c = 0.02: " << e_small * kR0_1080 << " px; c = 0.2: "
                                                                 << e_spec * kR0_1080 << " px");
  CHECK(e_small * kR0_1080 < 0.1);
  CHECK(e_spec > 100 * e_small);
}

TEST_CASE("Newton's inverse round-trips the forward model to a billionth of a pixel", "[core]") {
  const int k = GENERATE(0, 1, 2);
  const RadialPolynomial& f = kSpecChannels[static_cast<std::size_t>(k)];
  int most_iterations = 0;
  double worst = 0;
  for (int i = 0; i < kSweep; ++i) {
    const double r = 1.2 * i / (kSweep - 1);  // a little beyond the corners
    const NewtonInverse inv = inverse_newton(f, f(r));
    REQUIRE(inv.converged);
    most_iterations = std::max(most_iterations, inv.iterations);
    worst = std::max(worst, std::abs(inv.r_u - r));
  }
  INFO("channel " << k << ": at most " << most_iterations << " iterations, error " << worst * kR0_1080
                  << " px");
  CHECK(worst * kR0_1080 < 1e-9);
  CHECK(most_iterations <= 10);  // measured: 7 at r = 1 (the corners), 9 at 1.2
  // The same through the lens's pixel maps: screen → rendered → screen.
  const LensDistortion lens = spec_lens(1080, 1200, {12.0, -3.0});
  for (const glm::dvec2 p :
       {glm::dvec2(0.5, 0.5), glm::dvec2(1079.5, 0.5), glm::dvec2(700.25, 901.5), glm::dvec2(552.0, 597.0)}) {
    const glm::dvec2 back = lens.screen_from_rendered(lens.rendered_from_screen(p, k), k);
    CHECK_THAT(back.x, WithinAbs(p.x, 1e-9));
    CHECK_THAT(back.y, WithinAbs(p.y, 1e-9));
  }
}

TEST_CASE("The inverse table's error falls quadratically with its size", "[core]") {
  const int size = GENERATE(16, 32, 64, 128, 256);
  const RadialPolynomial& f = kSpecChannels[2];  // the strongest channel
  const auto error = [&](int n) {
    const InverseTable table(f, 1.0, n);
    return round_trip_error(f, 1.0, [&](double r_d) { return table(r_d); });
  };
  const double e = error(size), e2 = error(2 * size);
  INFO(size << " entries: " << e * kR0_1080 << " px; " << 2 * size << " entries: " << e2 * kR0_1080
            << " px; ratio " << e / e2);
  CHECK(e / e2 > 3.0);
  CHECK(e / e2 < 5.0);
  // Linear interpolation's bound h²/8·max|f⁻¹''|, with |f⁻¹''| = f''/f'³ below 1 on [0, 1] (about 0.7).
  const double h = f(1.0) / (size - 1);
  CHECK(e <= h * h / 8);
}

TEST_CASE("A model that folds inside the field of view is rejected naming the radius where it folds",
          "[core]") {
  const auto [c1, c2] =
      GENERATE(std::pair{-0.5, 0.05}, std::pair{-0.4, 0.0}, std::pair{0.3, -0.5}, std::pair{-1.0, 0.3});
  const double want = closed_form_fold(c1, c2);
  REQUIRE(want > 0);
  REQUIRE(want < 1.0);
  const RadialPolynomial f{c1, c2, 0.0};
  const auto got = fold_radius(f, 1.0);
  REQUIRE(got);
  CHECK_THAT(*got, WithinRel(want, 1e-9));
  CHECK_THAT(f.derivative(*got), WithinAbs(0.0, 1e-9));
  CHECK_FALSE(fold_radius(f, 0.99 * want));  // before the fold it is monotonic
  try {
    require_monotonic(f, 1.0, "test lens");
    FAIL("a folding model was accepted");
  } catch (const LensFoldError& e) {
    CHECK_THAT(e.radius, WithinRel(want, 1e-9));
    CHECK_THAT(e.what(), Contains("folds at r_u = " + six_digits(want)) && Contains("test lens"));
  }
  // Through a lens: the channel is named.
  LensDistortion lens = spec_lens(1080, 1200);
  lens.channels[1] = f;
  CHECK_THROWS_WITH(lens.validate(), Contains("green channel") && Contains(six_digits(want)));
  CHECK_THROWS_AS(InverseTable(f, 1.0, 64), LensFoldError);
}

TEST_CASE("Monotonic models pass fold detection, including a seventh-order term", "[core]") {
  for (const RadialPolynomial& f : kSpecChannels) CHECK_FALSE(fold_radius(f, 1.0));
  CHECK_FALSE(fold_radius(RadialPolynomial{-0.1, 0.0, 0.0}, 1.0));  // barrel, folds only at r = 1.83
  // c3 alone: 1 + 7c3·r⁶ = 0 at r = (−1/(7c3))^(1/6).
  const RadialPolynomial f{0.0, 0.0, -0.5};
  const auto r = fold_radius(f, 1.0);
  REQUIRE(r);
  CHECK_THAT(*r, WithinRel(std::pow(1.0 / 3.5, 1.0 / 6.0), 1e-9));
}
