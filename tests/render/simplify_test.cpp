#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "render/mesh.h"
#include "render/simplify.h"

using namespace mtp::render;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

constexpr double kQuadricSlack = 5.0;

// The largest distance inside the unit sphere of the mesh's surface, sampled at each triangle's
// vertices, edge midpoints and centroid (a triangle inscribed in the sphere dips deepest near its
// middle), skipping zero-area triangles.
double max_depth_below_unit_sphere(const Mesh& m) {
  double worst = 0;
  for (std::size_t f = 0; f < m.indices.size(); f += 3) {
    const glm::dvec3 a = m.vertices[m.indices[f]].position, b = m.vertices[m.indices[f + 1]].position,
                     c = m.vertices[m.indices[f + 2]].position;
    if (glm::length(glm::cross(b - a, c - a)) < 1e-12) continue;
    for (const glm::dvec3& p : {a, b, c, (a + b) / 2.0, (b + c) / 2.0, (c + a) / 2.0, (a + b + c) / 3.0})
      worst = std::max(worst, 1.0 - glm::length(p));
  }
  return worst;
}

}  // namespace

TEST_CASE("Simplifying the sphere to a fraction of its triangles keeps about that many", "[render]") {
  const double fraction = GENERATE(0.5, 0.25, 0.1, 0.02);
  const Mesh sphere = uv_sphere(50);
  const Simplified s = simplify(sphere, fraction, 1.0);
  const double target = fraction * double(sphere.triangle_count());
  CHECK_THAT(double(s.mesh.triangle_count()), WithinRel(target, 0.05));
  CHECK(s.mesh.triangle_count() <= static_cast<std::size_t>(target) + 1);
  CHECK(s.mesh.vertices.size() < sphere.vertices.size());
  for (std::uint32_t i : s.mesh.indices) REQUIRE(i < s.mesh.vertices.size());
  CHECK(s.error > 0);
}

TEST_CASE("The simplified sphere stays within the stated error of the unit sphere", "[render]") {
  const double bound = GENERATE(0.002, 0.01, 0.05);
  const Mesh sphere = uv_sphere(50);
  // The full mesh's own chords dip below the unit sphere by about (π/50)²/8 ≈ 0.0005.
  const double own = max_depth_below_unit_sphere(sphere);
  CHECK(own < 0.001);
  const Simplified s = simplify(sphere, 0.01, bound);
  INFO("bound " << bound << ", reached " << s.error << " with " << s.mesh.triangle_count() << " triangles");
  CHECK(s.error <= bound);
  // The error bound stops the collapses before the 1 % the fraction asks for.
  CHECK(s.mesh.triangle_count() > sphere.triangle_count() / 100);
  for (const Vertex& v : s.mesh.vertices) REQUIRE_THAT(glm::length(v.position), WithinAbs(1.0, 1e-6));
  // meshoptimizer's error is a quadric estimate (distance to the planes of the collapsed faces), not a
  // bound on the distance to the surface: measured here, the surface dips up to 4.0× the estimate below
  // the unit sphere (2.2×, 4.0×, 1.6× for these bounds), so the check allows kQuadricSlack.
  CHECK(max_depth_below_unit_sphere(s.mesh) <= kQuadricSlack * bound + own);
  CHECK(max_depth_below_unit_sphere(s.mesh) > own);
}

TEST_CASE("A fraction of 1 keeps the mesh as it is", "[render]") {
  const Mesh sphere = uv_sphere(20);
  const Simplified s = simplify(sphere, 1.0, 0.0);
  CHECK(s.error == 0);
  CHECK(s.mesh.indices == sphere.indices);
  REQUIRE(s.mesh.vertices.size() == sphere.vertices.size());
  for (std::size_t i = 0; i < sphere.vertices.size(); ++i)
    CHECK(s.mesh.vertices[i].position == sphere.vertices[i].position);
}

TEST_CASE("Simplifying with a fraction outside (0, 1] or a negative error is refused", "[render]") {
  const Mesh sphere = uv_sphere(8);
  CHECK_THROWS_AS(simplify(sphere, 0.0, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(simplify(sphere, 1.5, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(simplify(sphere, 0.5, -1.0), std::invalid_argument);
}
