#include "render/culling.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

namespace mtp::render {

BoundingSphere bounding_sphere(const Mesh& mesh) {
  BoundingSphere s;
  if (mesh.vertices.empty()) return s;
  glm::dvec3 lo(mesh.vertices[0].position), hi = lo;
  for (const Vertex& v : mesh.vertices) {
    lo = glm::min(lo, glm::dvec3(v.position));
    hi = glm::max(hi, glm::dvec3(v.position));
  }
  s.centre = (lo + hi) * 0.5;
  for (const Vertex& v : mesh.vertices)
    s.radius = std::max(s.radius, glm::length(glm::dvec3(v.position) - s.centre));
  return s;
}

BoundingSphere transformed(const BoundingSphere& s, const glm::dmat4& m) {
  const double scale =
      std::max({glm::length(glm::dvec3(m[0])), glm::length(glm::dvec3(m[1])), glm::length(glm::dvec3(m[2]))});
  return {glm::dvec3(m * glm::dvec4(s.centre, 1.0)), s.radius * scale};
}

CullResult cull_sphere(const BoundingSphere& world, const Camera& camera,
                       std::optional<double> cone_half_angle) {
  const glm::dvec3 c = glm::dvec3(camera.view() * glm::dvec4(world.centre, 1.0));  // eye space, -Z forward
  const double r = world.radius;
  const Fov& f = camera.projection.fov();
  // Inward unit normals of the four side planes through the eye, and the near and far planes.
  const std::array<glm::dvec3, 4> sides = {glm::dvec3(std::cos(f.angle_left), 0, std::sin(f.angle_left)),
                                           glm::dvec3(-std::cos(f.angle_right), 0, -std::sin(f.angle_right)),
                                           glm::dvec3(0, -std::cos(f.angle_up), -std::sin(f.angle_up)),
                                           glm::dvec3(0, std::cos(f.angle_down), std::sin(f.angle_down))};
  for (const glm::dvec3& n : sides)
    if (glm::dot(n, c) < -r) return CullResult::outside_frustum;
  if (-c.z + r < camera.near || -c.z - r > camera.far) return CullResult::outside_frustum;
  if (cone_half_angle) {
    const double t = -c.z;                              // along the axis
    const double e = std::sqrt(c.x * c.x + c.y * c.y);  // from the axis
    const double sn = std::sin(*cone_half_angle), cs = std::cos(*cone_half_angle);
    // Nearest point of the cone: on its surface when the centre projects in front of the apex, else
    // the apex itself.
    const double distance = e * sn + t * cs >= 0 ? e * cs - t * sn : std::sqrt(e * e + t * t);
    if (distance > r) return CullResult::outside_cone;
  }
  return CullResult::visible;
}

}  // namespace mtp::render
