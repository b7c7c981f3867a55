#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include "render/camera.h"

using namespace mtp;
using namespace mtp::render;
using Catch::Matchers::WithinAbs;

TEST_CASE("The eyes sit half the IPD either side of the head, turned with it", "[render]") {
  Pose head;
  head.position = {1, 1.7, -2};
  head.orientation = quat_from_yaw_pitch_roll(deg_to_rad(90), 0, 0);  // looking along -X
  const Projection p(Fov{-0.9, 0.8, 0.85, -0.85}, 100, 100);
  const Camera left = eye_camera(head, eye_offset(Eye::left, 0.064), p);
  const Camera right = eye_camera(head, eye_offset(Eye::right, 0.064), p);
  // Yaw +90° turns head +X (right) to world -Z, so the left eye is at +Z.
  CHECK_THAT(left.position().z, WithinAbs(-2 + 0.032, 1e-12));
  CHECK_THAT(right.position().z, WithinAbs(-2 - 0.032, 1e-12));
  CHECK_THAT(glm::distance(left.position(), right.position()), WithinAbs(0.064, 1e-12));
  // The ray through the optical centre (tangent 0) looks along the head's forward axis, world -X.
  const glm::dvec2 centre = *p.to_pixel({0, 0, -1});
  const glm::dvec3 d = left.ray_direction(centre);
  CHECK_THAT(d.x, WithinAbs(-1.0, 1e-12));
}

TEST_CASE("The clip matrix and the projection agree on a world point's pixel", "[render]") {
  Pose head;
  head.position = {0.1, 1.6, 0.3};
  head.orientation = quat_from_yaw_pitch_roll(0.4, -0.3, 0.1);
  const Projection p(Fov{-0.95, 0.7, 0.8, -0.9}, 1080, 1200);
  const Camera cam = eye_camera(head, eye_offset(Eye::right, 0.063), p, 0.05, 50);
  const glm::dvec2 px = GENERATE(glm::dvec2(10.5, 20.5), glm::dvec2(540, 600), glm::dvec2(1000.25, 1150.75));
  const glm::dvec3 world = cam.position() + 3.7 * cam.ray_direction(px);
  const glm::dvec4 c = cam.clip_from_world() * glm::dvec4(world, 1);
  CHECK_THAT((c.x / c.w * 0.5 + 0.5) * 1080, WithinAbs(px.x, 1e-8));
  CHECK_THAT((c.y / c.w * 0.5 + 0.5) * 1200, WithinAbs(px.y, 1e-8));
  CHECK(c.z / c.w > -1);
  CHECK(c.z / c.w < 1);
}
