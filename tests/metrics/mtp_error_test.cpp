// The projected MTP error against closed forms: yaw and pitch shift the view centre by f·tan θ, roll
// vanishes at the principal point and grows as 2·r·sin(θ/2) away from it, a translation at finite depth
// shifts by f·dx/depth, and an error beyond 90° falls back to the angle.
#include <catch2/catch.hpp>

#include <cmath>

#include "sim/metrics/mtp_error.h"

using namespace mtp;
using mtp::metrics::ErrorModel;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {
// 1000 × 1000 pixels over ±45°: f = 500 pixels per unit tangent, principal point (500, 500).
ErrorModel square(double depth = std::numeric_limits<double>::infinity(), Vec3 offset = Vec3(0, 0, 0)) {
  const double a = deg_to_rad(45.0);
  return ErrorModel({{Projection(Fov{-a, a, a, -a}, 1000, 1000), offset}}, depth);
}
Pose turned(const Vec3& axis, double deg) {
  Pose p;
  p.orientation = quat_from_axis_angle(axis, deg_to_rad(deg));
  return p;
}
}  // namespace

TEST_CASE("A yaw or pitch error moves the view centre by f times tan of the angle", "[metrics]") {
  const ErrorModel m = square();
  const double deg = GENERATE(0.01, 1.0, 10.0, 40.0);
  const glm::dvec2 centre(500, 500);
  for (const Vec3& axis : {Vec3(0, 1, 0), Vec3(1, 0, 0)}) {
    const double e = m.error_px(Pose{}, turned(axis, deg), 0, centre);
    CHECK_THAT(e, WithinRel(500.0 * std::tan(deg_to_rad(deg)), 1e-9));
  }
  // The small-angle value is the angle times the centre pixels per degree (500·π/180).
  CHECK_THAT(m.angle_px(Pose{}, turned({0, 1, 0}, deg)), WithinRel(deg * 500.0 * kPi / 180.0, 1e-9));
}

TEST_CASE("A roll error vanishes at the principal point and grows with the distance from it", "[metrics]") {
  const ErrorModel m = square();
  const double deg = GENERATE(0.5, 5.0, 30.0);
  const Pose roll = turned({0, 0, 1}, deg);
  CHECK_THAT(m.error_px(Pose{}, roll, 0, {500, 500}), WithinAbs(0.0, 1e-9));
  for (double r : {10.0, 100.0, 400.0}) {
    // Rotating the image about the view axis moves a pixel at radius r along a chord: 2·r·sin(θ/2).
    CHECK_THAT(m.error_px(Pose{}, roll, 0, {500 + r, 500}), WithinRel(2 * r * std::sin(deg_to_rad(deg) / 2), 1e-9));
    CHECK_THAT(m.error_px(Pose{}, roll, 0, {500, 500 - r}), WithinRel(2 * r * std::sin(deg_to_rad(deg) / 2), 1e-9));
  }
}

TEST_CASE("At finite depth a translation counts, and at infinite depth it does not", "[metrics]") {
  const double depth = GENERATE(0.5, 2.0, 10.0);
  const double dx = GENERATE(0.001, 0.01, 0.1);
  Pose moved;
  moved.position = Vec3(dx, 0, 0);
  // The point drawn at the centre, at `depth`, seen from an eye moved dx sideways: f·dx/depth pixels.
  CHECK_THAT(square(depth).error_px(Pose{}, moved, 0, {500, 500}), WithinRel(500.0 * dx / depth, 1e-9));
  CHECK_THAT(square().error_px(Pose{}, moved, 0, {500, 500}), WithinAbs(0.0, 1e-12));
}

TEST_CASE("An eye off the centre of rotation sees parallax from a head turn only at finite depth", "[metrics]") {
  const Vec3 eye(-0.032, 0.08, -0.09);  // half an IPD left, a neck model up and forward
  const Pose yaw = turned({0, 1, 0}, 2.0);
  const double far = square(1e12, eye).error_px(Pose{}, yaw, 0, {500, 500});
  CHECK_THAT(far, WithinRel(square().error_px(Pose{}, yaw, 0, {500, 500}), 1e-6));
  // At 0.5 m the eye's own displacement (|R·e − e| ≈ θ·|e_xz|, sideways) adds about f·θ·|e_xz|/depth.
  const double near = square(0.5, eye).error_px(Pose{}, yaw, 0, {500, 500});
  const double e_xz = std::hypot(eye.x, eye.z);
  const double extra = 500.0 * deg_to_rad(2.0) * e_xz / 0.5;
  CHECK(std::abs(near - far) > 0.5 * extra * 0.09 / e_xz);  // the forward offset's sideways swing
  CHECK(std::abs(near - far) < 1.5 * extra);
}

TEST_CASE("An error beyond 90 degrees is the angle times the centre pixels per degree, never NaN", "[metrics]") {
  const ErrorModel m = square();
  for (double deg : {90.0, 135.0, 180.0}) {
    const double e = m.error_px(Pose{}, turned({0, 1, 0}, deg), 0, {500, 500});
    REQUIRE(std::isfinite(e));
    CHECK_THAT(e, WithinRel(deg * 500.0 * kPi / 180.0, 1e-9));
  }
}
