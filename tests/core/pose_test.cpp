#include <catch2/catch.hpp>

#include "sim/core/pose.h"

using namespace mtp;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("The angle between orientations is accurate from microradians to pi", "[core]") {
  const double angle = GENERATE(1e-9, 1e-6, 1e-3, 0.5, 3.0, kPi);
  const Quat a = quat_from_yaw_pitch_roll(0.3, -0.2, 0.1);
  const Quat b = a * quat_from_axis_angle(glm::normalize(Vec3(1, 2, 3)), angle);
  // Composing a and the small rotation rounds its components by ~1e-16; 2·acos(w) would be off by ~1e-8.
  CHECK_THAT(angle_between(a, b), WithinRel(angle, 1e-9) || WithinAbs(angle, 1e-15));
  CHECK_THAT(angle_between(a, -b), WithinRel(angle, 1e-9) || WithinAbs(angle, 1e-15));  // q, -q: one rotation
}

TEST_CASE("Yaw turns the forward axis -Z towards -X (to the left)", "[core]") {
  const Quat q = quat_from_yaw_pitch_roll(deg_to_rad(90), 0, 0);
  const Vec3 f = q * Vec3(0, 0, -1);
  CHECK_THAT(f.x, WithinAbs(-1.0, 1e-12));
  CHECK_THAT(f.z, WithinAbs(0.0, 1e-12));
}

TEST_CASE("The rotation vector and its exponential are inverse maps", "[core]") {
  const Vec3 v = GENERATE(Vec3(1e-9, 0, 0), Vec3(0.1, -0.2, 0.3), Vec3(0, 3.0, 0));
  const Vec3 back = rotation_vector(quat_from_rotation_vector(v));
  CHECK_THAT(back.x, WithinAbs(v.x, 1e-15));
  CHECK_THAT(back.y, WithinAbs(v.y, 1e-15));
  CHECK_THAT(back.z, WithinAbs(v.z, 1e-15));
}
