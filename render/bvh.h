// bvh.h: a bounding volume hierarchy over triangles, built with the surface area heuristic.
//
// Models: a binary BVH of axis-aligned boxes (MacDonald & Booth 1990's SAH, evaluated over kSahBins
// bins of the centroid bounds along the widest axis, as Wald 2007), leaves of at most kMaxLeafSize
// triangles; closest-hit traversal near child first with Möller–Trumbore ray–triangle tests
// (Möller & Trumbore 1997, evaluated in double so the thin triangles at a sphere's poles and grazing rays
// keep their digits), two-sided (no back-face culling, as Embree's default), t in [t_min, t_max].
// Barycentric tests accept kEdgeTolerance beyond the edges, so a ray exactly through a shared edge (the
// sphere's seam, a pixel centre on an edge) hits one of its triangles instead of slipping through both.
// Ignores: refitting, instancing, SIMD packets, spatial splits, exact watertightness (Woop et al. 2013).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>

namespace mtp::render {

constexpr int kSahBins = 16;
constexpr int kMaxLeafSize = 4;
constexpr float kEdgeTolerance = 1e-6f;  // barycentric slack at the edges
constexpr int kMaxDepth = 60;            // deeper nodes become (larger) leaves

struct Ray {
  glm::vec3 origin{0.0f};
  glm::vec3 direction{0.0f, 0.0f, -1.0f};
  float t_min = 0.0f;
  float t_max = 3.0e38f;
};

struct RayHit {
  float t = 0;
  std::uint32_t triangle = 0;  // index into the triangles the BVH was built from
  float u = 0, v = 0;          // barycentrics of the triangle's second and third vertices
};

// Möller–Trumbore: the hit of ray r with triangle (p0, p1, p2), if any within [t_min, t_max].
std::optional<RayHit> intersect_triangle(const Ray& r, const glm::vec3& p0, const glm::vec3& p1,
                                         const glm::vec3& p2);

class Bvh {
 public:
  // Builds over triangles given as three corners each (corners.size() a multiple of 3).
  explicit Bvh(std::vector<glm::vec3> corners);

  std::optional<RayHit> closest_hit(const Ray& r) const;
  std::size_t triangle_count() const { return order_.size(); }
  std::size_t node_count() const { return nodes_.size(); }
  int depth() const { return depth_; }

 private:
  struct Node {
    glm::vec3 lo, hi;
    std::uint32_t first = 0;  // leaf: first index into order_; inner: left child (right = first + 1)
    std::uint32_t count = 0;  // leaf: triangle count; inner: 0
  };
  void build(std::uint32_t node, std::uint32_t begin, std::uint32_t end, int depth,
             const std::vector<glm::vec3>& centroids);
  std::vector<glm::vec3> corners_;    // during the build by original index, then in leaf order (order_'s)
  std::vector<std::uint32_t> order_;  // leaf ranges index this; order_[i] is the original triangle index
  std::vector<Node> nodes_;
  int depth_ = 0;
};

}  // namespace mtp::render
