#include <catch2/catch.hpp>

#include <cmath>

#include <glm/geometric.hpp>

#include "render/shading.h"

using namespace mtp::render;
using Catch::Matchers::WithinAbs;

namespace {
Material matte() {
  Material m;
  m.ambient = glm::vec3(0.05f);
  m.diffuse = glm::vec3(0.6f, 0.4f, 0.2f);
  m.specular = glm::vec3(0.0f);
  return m;
}
}  // namespace

TEST_CASE("Lambert's law: diffuse light goes with the cosine of the incidence angle", "[render]") {
  const double angle = GENERATE(0.0, 0.4, 1.0, 1.5);
  Lighting l;
  l.ambient = glm::vec3(1.0f);
  l.directional.push_back({glm::vec3(std::sin(angle), 0, std::cos(angle)), glm::vec3(0.9f)});
  const glm::vec3 c = shade(matte(), l, glm::vec3(0), glm::vec3(0, 0, 1), glm::vec3(3, 1, 2));
  CHECK_THAT(c.r, WithinAbs(0.05 + 0.6 * 0.9 * std::cos(angle), 1e-6));  // independent of the eye
  CHECK_THAT(c.b, WithinAbs(0.05 + 0.2 * 0.9 * std::cos(angle), 1e-6));
}

TEST_CASE("A light behind the surface leaves only the ambient term, no highlight", "[render]") {
  Material m = matte();
  m.specular = glm::vec3(1.0f);
  Lighting l;
  l.ambient = glm::vec3(0.5f);
  l.directional.push_back({glm::normalize(glm::vec3(0, 0.2f, -1)), glm::vec3(1.0f)});
  l.point.push_back({glm::vec3(0, 0, -2), glm::vec3(1.0f)});
  const glm::vec3 c = shade(m, l, glm::vec3(0), glm::vec3(0, 0, 1), glm::vec3(0, 0, -3));
  CHECK_THAT(c.r, WithinAbs(0.025, 1e-7));
}

TEST_CASE("Blinn-Phong peaks where the normal bisects light and eye, falling as cos^x", "[render]") {
  Material m = matte();
  m.diffuse = glm::vec3(0.0f);
  m.ambient = glm::vec3(0.0f);
  m.specular = glm::vec3(0.5f);
  m.shininess = GENERATE(8.0f, 32.0f, 100.0f);
  Lighting l;
  const glm::vec3 to_light = glm::normalize(glm::vec3(1, 0, 1));
  l.directional.push_back({to_light, glm::vec3(1.0f)});
  // Mirror configuration: the eye along (-1, 0, 1) from the point.
  CHECK_THAT(shade(m, l, glm::vec3(0), glm::vec3(0, 0, 1), glm::vec3(-1, 0, 1)).g, WithinAbs(0.5, 1e-5));
  // Eye straight above: the bisector is 22.5° from the normal.
  const double expected = 0.5 * std::pow(std::cos(3.14159265358979 / 8), double(m.shininess));
  CHECK_THAT(shade(m, l, glm::vec3(0), glm::vec3(0, 0, 1), glm::vec3(0, 0, 5)).g, WithinAbs(expected, 1e-6));
}

TEST_CASE("Several lights add (eq. 7.6), and the sum is clamped to 1", "[render]") {
  Material m = matte();
  m.specular = glm::vec3(0.3f);
  const DirectionalLight a{glm::normalize(glm::vec3(0.3f, 0.1f, 1)), glm::vec3(0.4f)};
  const PointLight b{glm::vec3(-1, 2, 3), glm::vec3(0.2f, 0.3f, 0.5f)};
  const glm::vec3 p(0.2f, -0.1f, 0), n(0, 0, 1), eye(0.5f, 0.5f, 2);
  Lighting la, lb, both;
  la.directional = {a};
  lb.point = {b};
  both.directional = {a};
  both.point = {b};
  la.ambient = lb.ambient = both.ambient = glm::vec3(1.0f);
  const glm::vec3 sum = shade(m, la, p, n, eye) + shade(m, lb, p, n, eye) - m.ambient;
  const glm::vec3 c = shade(m, both, p, n, eye);
  for (int k = 0; k < 3; ++k) CHECK_THAT(c[k], WithinAbs(sum[k], 1e-6));
  Lighting bright;
  bright.directional = {{n, glm::vec3(10.0f)}};
  CHECK(shade(m, bright, p, n, eye) == glm::vec3(1.0f));
}

TEST_CASE("The texture colour modulates the ambient and diffuse terms, not the highlight", "[render]") {
  Material m = matte();
  m.specular = glm::vec3(0.2f);
  Lighting l;
  l.ambient = glm::vec3(1.0f);
  l.directional.push_back({glm::vec3(0, 0, 1), glm::vec3(0.5f)});
  const glm::vec3 plain = shade(m, l, glm::vec3(0), glm::vec3(0, 0, 1), glm::vec3(0, 0, 1));
  const glm::vec3 dark = shade(m, l, glm::vec3(0), glm::vec3(0, 0, 1), glm::vec3(0, 0, 1), glm::vec3(0.0f));
  CHECK_THAT(dark.r, WithinAbs(0.2 * 0.5, 1e-6));  // the highlight alone
  CHECK_THAT(plain.r, WithinAbs(0.05 + 0.6 * 0.5 + 0.1, 1e-6));
}
