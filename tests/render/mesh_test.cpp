#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include "render/mesh.h"

using namespace mtp::render;
using Catch::Matchers::WithinAbs;

TEST_CASE("The spec's UV spheres have the spec's triangle and vertex counts", "[render]") {
  const auto [stacks, triangles, vertices] =
      GENERATE(table<int, std::size_t, std::size_t>({{50, 10000, 5151}, {158, 99856, 50403}}));
  const Mesh m = uv_sphere(stacks);
  CHECK(m.triangle_count() == triangles);
  CHECK(m.vertices.size() == vertices);
  for (const Vertex& v : m.vertices) {
    CHECK_THAT(glm::length(v.position), WithinAbs(1.0, 1e-6));
    CHECK(v.normal == v.position);
  }
}

TEST_CASE("The UV sphere's triangles face outwards, except the zero-area pole triangles", "[render]") {
  const Mesh m = uv_sphere(12);
  int degenerate = 0;
  for (std::size_t f = 0; f < m.indices.size(); f += 3) {
    const glm::vec3 a = m.vertices[m.indices[f]].position, b = m.vertices[m.indices[f + 1]].position,
                    c = m.vertices[m.indices[f + 2]].position;
    const glm::vec3 n = glm::cross(b - a, c - a);
    if (glm::length(n) < 1e-9f) {
      ++degenerate;
      continue;
    }
    CHECK(glm::dot(n, a + b + c) > 0);  // counter-clockwise seen from outside
  }
  CHECK(degenerate == 2 * 24);  // 2·L
  // The seam column duplicates column 0 in position, not in u.
  CHECK(m.vertices[24].position == m.vertices[0].position);
  CHECK(m.vertices[6 * 25 + 24].uv.x == 1.0f);
}

TEST_CASE("A grid plane has 2·n² triangles facing +Z", "[render]") {
  const Mesh m = grid_plane(3);
  CHECK(m.triangle_count() == 18);
  CHECK(m.vertices.size() == 16);
  for (std::size_t f = 0; f < m.indices.size(); f += 3) {
    const glm::vec3 a = m.vertices[m.indices[f]].position, b = m.vertices[m.indices[f + 1]].position,
                    c = m.vertices[m.indices[f + 2]].position;
    CHECK(glm::cross(b - a, c - a).z > 0);
  }
  CHECK_THROWS_AS(grid_plane(0), std::invalid_argument);
  CHECK_THROWS_AS(uv_sphere(0), std::invalid_argument);
}
