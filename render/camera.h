// camera.h: the camera of one eye, from a head pose, an eye offset and the eye's projection.
//
// Models: the eye sits at `eye_offset` in the head frame (±IPD/2 along +X for the two eyes) and looks
// along the head's -Z; its projection (sim/core/projection.h, an OpenXR XrFovf frustum over the eye's
// pixels) is the same value the pixel-error metric uses. The view matrix is the inverse of the eye's
// pose; the clip matrix is the projection's GL matrix with near/far. An optional guard band renders a
// larger image at the same pixel density (Projection::with_guard_band) for late warps. Ignores: eye
// rotation (vergence), per-eye canting of displays, lens distortion (a later pass).
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "sim/core/pose.h"
#include "sim/core/projection.h"

namespace mtp::render {

enum class Eye { left, right };

struct Camera {
  Projection projection;
  glm::dmat4 world_from_eye{1.0};  // the eye's pose
  double near = 0.1, far = 100.0;

  glm::dmat4 view() const;             // eye_from_world
  glm::dmat4 clip_from_world() const;  // projection.clip_matrix(near, far) · view()
  glm::dvec3 position() const { return glm::dvec3(world_from_eye[3]); }
  // The world-space unit direction of the ray through pixel coordinates (x, y) (y up).
  glm::dvec3 ray_direction(const glm::dvec2& pixel) const;
};

// The eye's offset in the head frame: (-ipd/2, 0, 0) for the left eye, (+ipd/2, 0, 0) for the right.
glm::dvec3 eye_offset(Eye eye, double ipd_m);
// The camera of an eye at `offset` (head frame) of a head at `head`.
Camera eye_camera(const Pose& head, const glm::dvec3& offset, const Projection& projection, double near = 0.1,
                  double far = 100.0);

}  // namespace mtp::render
