#include "render/shading.h"

#include <cmath>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace mtp::render {
namespace {

// x^e for the integer shininess of the benchmark by squaring (exact to float rounding), pow otherwise.
float power(float x, float e) {
  if (e == 32.0f) {
    float r = x * x;  // ^2
    r *= r;           // ^4
    r *= r;           // ^8
    r *= r;           // ^16
    return r * r;     // ^32
  }
  return std::pow(x, e);
}

void add_light(const Material& m, const glm::vec3& n, const glm::vec3& v, const glm::vec3& to_light,
               const glm::vec3& intensity, const glm::vec3& dt, glm::vec3& out) {
  const float ndl = glm::dot(n, to_light);
  if (!(ndl > 0.0f)) return;
  out += dt * intensity * ndl;
  if (m.specular == glm::vec3(0.0f)) return;
  const glm::vec3 b = glm::normalize(to_light + v);
  const float ndb = std::max(glm::dot(n, b), 0.0f);
  out += m.specular * intensity * power(ndb, m.shininess);
}

}  // namespace

glm::vec3 shade(const Material& m, const Lighting& l, const glm::vec3& p, const glm::vec3& n,
                const glm::vec3& eye, const glm::vec3& t) {
  glm::vec3 out = m.ambient * t * l.ambient;
  const glm::vec3 v = glm::normalize(eye - p);
  const glm::vec3 dt = m.diffuse * t;
  for (const auto& d : l.directional) add_light(m, n, v, d.to_light, d.intensity, dt, out);
  for (const auto& pl : l.point) add_light(m, n, v, glm::normalize(pl.position - p), pl.intensity, dt, out);
  return glm::clamp(out, 0.0f, 1.0f);
}

}  // namespace mtp::render
