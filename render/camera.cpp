#include "render/camera.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

namespace mtp::render {

glm::dmat4 Camera::view() const {
  return glm::affineInverse(world_from_eye);
}

glm::dmat4 Camera::clip_from_world() const {
  return projection.clip_matrix(near, far) * view();
}

glm::dvec3 Camera::ray_direction(const glm::dvec2& pixel) const {
  return glm::normalize(glm::dmat3(world_from_eye) * projection.direction(pixel));
}

glm::dvec3 eye_offset(Eye eye, double ipd_m) {
  return {eye == Eye::left ? -0.5 * ipd_m : 0.5 * ipd_m, 0.0, 0.0};
}

Camera eye_camera(const Pose& head, const glm::dvec3& offset, const Projection& projection, double near,
                  double far) {
  const glm::dmat4 world_from_head =
      glm::translate(glm::dmat4(1.0), head.position) * glm::mat4_cast(head.orientation);
  return Camera{projection, world_from_head * glm::translate(glm::dmat4(1.0), offset), near, far};
}

}  // namespace mtp::render
