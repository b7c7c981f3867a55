#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include "render/bvh.h"
#include "render/mesh.h"
#include "sim/core/random.h"

using namespace mtp;
using namespace mtp::render;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {
glm::vec3 random_point(RandomStream& rng, float r) {
  return {float(rng.uniform(-r, r)), float(rng.uniform(-r, r)), float(rng.uniform(-r, r))};
}
}  // namespace

TEST_CASE("Moller-Trumbore finds a triangle's hit point and barycentrics in closed form", "[render]") {
  const glm::vec3 p0(0, 0, -2), p1(2, 0, -2), p2(0, 2, -2);
  const float u = GENERATE(0.1f, 0.25f, 0.6f), v = GENERATE(0.05f, 0.3f);
  const glm::vec3 target = p0 + u * (p1 - p0) + v * (p2 - p0);
  const Ray r{glm::vec3(0.3f, 0.2f, 1.0f), glm::normalize(target - glm::vec3(0.3f, 0.2f, 1.0f))};
  const auto h = intersect_triangle(r, p0, p1, p2);
  REQUIRE(h);
  CHECK_THAT(h->u, WithinAbs(u, 1e-5));
  CHECK_THAT(h->v, WithinAbs(v, 1e-5));
  CHECK_THAT(h->t, WithinRel(glm::length(target - r.origin), 1e-5f));
  // Two-sided: the same ray through the triangle wound the other way hits it too.
  CHECK(intersect_triangle(r, p0, p2, p1));
  // Outside the triangle, behind the origin, and degenerate triangles: no hit.
  CHECK_FALSE(intersect_triangle(Ray{r.origin, glm::normalize(p1 + p2 - r.origin)}, p0, p1, p2));
  CHECK_FALSE(intersect_triangle(Ray{r.origin, -r.direction}, p0, p1, p2));
  CHECK_FALSE(intersect_triangle(r, p0, p0, p2));
}

TEST_CASE("The BVH's closest hit is the brute-force closest hit", "[render]") {
  const std::uint64_t seed = GENERATE(1, 2, 3);
  RandomStream rng(seed);
  std::vector<glm::vec3> corners;
  for (int i = 0; i < 2000; ++i) {
    const glm::vec3 c = random_point(rng, 5);
    for (int k = 0; k < 3; ++k) corners.push_back(c + random_point(rng, 0.4f));
  }
  const Bvh bvh(corners);
  CHECK(bvh.triangle_count() == 2000);
  CHECK(bvh.depth() < 40);
  int hits = 0;
  for (int i = 0; i < 500; ++i) {
    const Ray r{random_point(rng, 7), glm::normalize(random_point(rng, 1))};
    std::optional<RayHit> best;
    for (std::uint32_t t = 0; t < 2000; ++t)
      if (auto h = intersect_triangle(r, corners[3 * t], corners[3 * t + 1], corners[3 * t + 2]))
        if (!best || h->t < best->t) best = RayHit{h->t, t, h->u, h->v};
    const auto got = bvh.closest_hit(r);
    REQUIRE(got.has_value() == best.has_value());
    if (best) {
      ++hits;
      CHECK(got->triangle == best->triangle);
      CHECK(got->t == best->t);
    }
  }
  CHECK(hits > 50);  // the rays do hit things
}

TEST_CASE("The SAH BVH of the spec sphere is shallow and finds its surface", "[render]") {
  const Mesh m = uv_sphere(50);
  std::vector<glm::vec3> corners;
  for (auto i : m.indices) corners.push_back(m.vertices[i].position);
  const Bvh bvh(corners);
  CHECK(bvh.depth() < 30);
  CHECK(bvh.node_count() < 2 * bvh.triangle_count());
  const float z = GENERATE(-0.5f, 0.0f, 0.7f);
  const auto h = bvh.closest_hit(Ray{glm::vec3(0, z, 5), glm::vec3(0, 0, -1)});
  REQUIRE(h);
  // The faceted sphere lies within the unit sphere, and within 1 - cos(pi/50) of it.
  const float expected = 5.0f - std::sqrt(1.0f - z * z);
  CHECK(h->t >= expected - 1e-5f);
  CHECK(h->t <= expected + 0.002f / std::sqrt(1.0f - z * z));
}

TEST_CASE("The wide BVH's float-filtered traversal finds the double test's hits on the sphere", "[render]") {
  // The traversal (kBvhWidth-wide nodes, a float test that only rules triangles out, the double test for
  // the rest) against brute force over the double test: the same closest t on random rays into the
  // sphere, rays exactly through its vertices and edge midpoints (shared by two triangles), and grazing
  // rays; every ray aimed at the interior from outside hits (no ray slips through the closed mesh).
  const int stacks = GENERATE(50, 158);
  const Mesh m = uv_sphere(stacks);
  std::vector<glm::vec3> corners;
  for (auto i : m.indices) corners.push_back(m.vertices[i].position);
  const Bvh bvh(corners);
  const auto n_tris = static_cast<std::uint32_t>(corners.size() / 3);
  const auto brute = [&](const Ray& r) {
    std::optional<RayHit> best;
    for (std::uint32_t t = 0; t < n_tris; ++t)
      if (auto h = intersect_triangle(r, corners[3 * t], corners[3 * t + 1], corners[3 * t + 2]))
        if (!best || h->t < best->t) best = RayHit{h->t, t, h->u, h->v};
    return best;
  };
  RandomStream rng{static_cast<std::uint64_t>(stacks)};
  const auto outside = [&] {
    const glm::vec3 p = random_point(rng, 1);
    return glm::normalize(p) * float(rng.uniform(1.5, 6.0));
  };
  const auto same = [&](const Ray& r, bool must_hit) {
    const auto want = brute(r), got = bvh.closest_hit(r);
    // The same ray as lane k of a packet of kPacketSize random rays gets the same closest t.
    Ray packet[kPacketSize];
    for (auto& p : packet) p = Ray{outside(), glm::normalize(random_point(rng, 1))};
    const int lane = static_cast<int>(rng.uniform() * kPacketSize) % kPacketSize;
    packet[lane] = r;
    // A packet of lane + 1 rays (a quad cut by the image's edge has fewer than kPacketSize).
    std::optional<RayHit> packed[kPacketSize];
    bvh.closest_hits(packet, lane + 1, packed);
    for (int k = 0; k <= lane; ++k) {
      const auto single = bvh.closest_hit(packet[k]);
      REQUIRE(packed[k].has_value() == single.has_value());
      if (single) CHECK(packed[k]->t == single->t);
    }
    REQUIRE(got.has_value() == want.has_value());
    if (must_hit) REQUIRE(got.has_value());
    if (!got) return;
    INFO("ray " << r.origin.x << " " << r.origin.y << " " << r.origin.z << " dir " << r.direction.x << " "
                << r.direction.y << " " << r.direction.z << " want tri " << want->triangle << " got "
                << got->triangle);
    CHECK(got->t == want->t);
    // On a tie (a ray through a shared edge or vertex) either triangle is the closest hit.
    const std::uint32_t k = got->triangle;
    const auto own = intersect_triangle(r, corners[3 * k], corners[3 * k + 1], corners[3 * k + 2]);
    REQUIRE(own);
    CHECK(own->t == got->t);
  };
  for (int i = 0; i < 300; ++i) {  // into the interior (within 0.9 of the centre: inside the facets)
    const glm::vec3 o = outside(), target = random_point(rng, 0.5f);
    same(Ray{o, glm::normalize(target - o)}, true);
  }
  for (int i = 0; i < 300; ++i) {  // exactly at a vertex or an edge midpoint of a random triangle
    const auto t = static_cast<std::uint32_t>(rng.uniform() * n_tris) % n_tris;
    const glm::vec3 a = corners[3 * t], b = corners[3 * t + 1 + std::uint32_t(i % 2)];
    const glm::vec3 target = i % 3 == 0 ? a : 0.5f * (a + b);
    const glm::vec3 o = glm::normalize(target) * 3.0f + random_point(rng, 0.5f);
    same(Ray{o, glm::normalize(target - o)}, true);
  }
  for (int i = 0; i < 300; ++i) {  // grazing: nearly tangent at a point just inside or outside the surface
    const glm::vec3 n = glm::normalize(random_point(rng, 1));
    const glm::vec3 tangent = glm::normalize(glm::cross(n, glm::normalize(random_point(rng, 1))));
    const glm::vec3 p = n * float(rng.uniform(0.995, 1.001));
    const glm::vec3 o = p - 3.0f * tangent;
    same(Ray{o, glm::normalize(p - o)}, false);
  }
}

TEST_CASE("An empty BVH hits nothing", "[render]") {
  const Bvh bvh({});
  CHECK_FALSE(bvh.closest_hit(Ray{}));
}
