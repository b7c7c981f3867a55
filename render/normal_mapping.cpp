#include "render/normal_mapping.h"

#include <cmath>

#include <glm/geometric.hpp>

#include "render/texture.h"

namespace mtp::render {

SurfaceDerivatives surface_derivatives(const glm::vec3& p0, const glm::vec3& p1, const glm::vec3& p2,
                                       const glm::vec2& uv0, const glm::vec2& uv1, const glm::vec2& uv2) {
  const glm::vec3 e1 = p1 - p0, e2 = p2 - p0;
  const glm::vec2 d1 = uv1 - uv0, d2 = uv2 - uv0;
  const float det = d1.x * d2.y - d1.y * d2.x;
  if (!(std::abs(det) > 1e-20f)) return {};
  const float inv = 1.0f / det;
  // e1 = P_u d1.u + P_v d1.v, e2 = P_u d2.u + P_v d2.v, solved for P_u, P_v.
  return {(e1 * d2.y - e2 * d1.y) * inv, (e2 * d1.x - e1 * d2.x) * inv};
}

glm::vec3 normal_mapped(const glm::vec3& n, const SurfaceDerivatives& d, const glm::vec3& rgb) {
  const glm::vec3 t0 = d.dp_du - n * glm::dot(n, d.dp_du);
  const float len = glm::length(t0);
  if (!(len > 0.0f)) return n;  // no tangent frame: the map cannot be oriented
  const glm::vec3 t = t0 / len;
  const float handed = glm::dot(glm::cross(d.dp_du, d.dp_dv), n) < 0.0f ? -1.0f : 1.0f;
  const glm::vec3 b = handed * glm::cross(n, t);
  const glm::vec3 m = rgb * 2.0f - 1.0f;
  const glm::vec3 w = m.x * t + m.y * b + m.z * n;
  const float wl = glm::length(w);
  return wl > 0.0f ? w / wl : n;
}

glm::vec3 bump_mapped(const glm::vec3& n, const SurfaceDerivatives& d, glm::vec2 dh) {
  const glm::vec3 w = n * glm::length(glm::cross(d.dp_du, d.dp_dv)) + dh.x * glm::cross(n, d.dp_dv) -
                      dh.y * glm::cross(n, d.dp_du);
  const float wl = glm::length(w);
  return wl > 0.0f ? w / wl : n;
}

glm::vec3 surface_normal(const Material& m, const glm::vec3& n, glm::vec2 uv, const SurfaceDerivatives& d) {
  glm::vec3 out = n;
  const glm::vec2 st = uv * m.uv_scale;
  if (m.normal_map) out = normal_mapped(out, d, glm::vec3(m.normal_map->bilinear(0, st)));
  if (m.bump_map && m.bump_height != 0.0f) {
    const MipLevel& l = m.bump_map->level(0);
    const float du = 1.0f / float(l.width), dv = 1.0f / float(l.height);
    const auto h = [&](glm::vec2 p) { return m.bump_height * m.bump_map->bilinear(0, p).r; };
    const glm::vec2 dh((h(st + glm::vec2(du, 0)) - h(st - glm::vec2(du, 0))) / (2 * du),
                       (h(st + glm::vec2(0, dv)) - h(st - glm::vec2(0, dv))) / (2 * dv));
    out = bump_mapped(out, d, dh);
  }
  return out;
}

}  // namespace mtp::render
