#include "render/bvh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace mtp::render {
namespace {

struct Box {
  glm::vec3 lo{3.0e38f}, hi{-3.0e38f};
  void grow(const glm::vec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  void grow(const Box& b) {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
  }
  float area() const {
    const glm::vec3 d = hi - lo;
    return d.x < 0 ? 0.0f : 2.0f * (d.x * d.y + d.y * d.z + d.z * d.x);
  }
};

// Slab test; returns the entry distance or +inf when the box is missed. Inlined: it runs twice per
// inner node visited.
[[gnu::always_inline]] inline float hit_box(const glm::vec3& lo, const glm::vec3& hi, const glm::vec3& o,
                                            const glm::vec3& inv_d, float t_min, float t_max) {
  const float x0 = (lo.x - o.x) * inv_d.x, x1 = (hi.x - o.x) * inv_d.x;
  const float y0 = (lo.y - o.y) * inv_d.y, y1 = (hi.y - o.y) * inv_d.y;
  const float z0 = (lo.z - o.z) * inv_d.z, z1 = (hi.z - o.z) * inv_d.z;
  const float enter = std::max(std::max(std::min(x0, x1), std::min(y0, y1)), std::max(std::min(z0, z1), t_min));
  const float leave = std::min(std::min(std::max(x0, x1), std::max(y0, y1)), std::min(std::max(z0, z1), t_max));
  return enter <= leave ? enter : INFINITY;
}

}  // namespace

std::optional<RayHit> intersect_triangle(const Ray& r, const glm::vec3& p0, const glm::vec3& p1,
                                         const glm::vec3& p2) {
  // In double: thin triangles (the sphere's poles) and grazing rays keep their digits.
  const glm::dvec3 o(r.origin), dir(r.direction), a(p0);
  const glm::dvec3 e1 = glm::dvec3(p1) - a, e2 = glm::dvec3(p2) - a;
  const glm::dvec3 pv = glm::cross(dir, e2);
  const double det = glm::dot(e1, pv);
  if (det == 0.0 || !std::isfinite(det)) return std::nullopt;  // parallel or degenerate (zero area)
  const double inv = 1.0 / det;
  const glm::dvec3 tv = o - a;
  const double u = glm::dot(tv, pv) * inv;
  if (u < -kEdgeTolerance || u > 1.0 + kEdgeTolerance) return std::nullopt;
  const glm::dvec3 qv = glm::cross(tv, e1);
  const double v = glm::dot(dir, qv) * inv;
  if (v < -kEdgeTolerance || u + v > 1.0 + kEdgeTolerance) return std::nullopt;
  const double t = glm::dot(e2, qv) * inv;
  if (t < r.t_min || t > r.t_max) return std::nullopt;
  return RayHit{static_cast<float>(t), 0, static_cast<float>(u), static_cast<float>(v)};
}

Bvh::Bvh(std::vector<glm::vec3> corners) : corners_(std::move(corners)) {
  if (corners_.size() % 3 != 0) throw std::invalid_argument("Bvh: corners must come in threes");
  const auto n = static_cast<std::uint32_t>(corners_.size() / 3);
  order_.resize(n);
  std::vector<glm::vec3> centroids(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    order_[i] = i;
    centroids[i] = (corners_[3 * i] + corners_[3 * i + 1] + corners_[3 * i + 2]) / 3.0f;
  }
  nodes_.reserve(2 * static_cast<std::size_t>(n) + 1);
  nodes_.push_back({});
  if (n > 0) build(0, 0, n, 1, centroids);
  // The corners into leaf order, so that a leaf's triangles sit side by side in memory.
  std::vector<glm::vec3> by_leaf;
  by_leaf.reserve(corners_.size());
  for (const std::uint32_t t : order_)
    for (std::uint32_t k = 0; k < 3; ++k) by_leaf.push_back(corners_[3 * t + k]);
  corners_ = std::move(by_leaf);
}

void Bvh::build(std::uint32_t node, std::uint32_t begin, std::uint32_t end, int depth,
                const std::vector<glm::vec3>& centroids) {
  depth_ = std::max(depth_, depth);
  Box bounds, cbounds;
  for (std::uint32_t i = begin; i < end; ++i) {
    const std::uint32_t t = order_[i];
    for (int k = 0; k < 3; ++k) bounds.grow(corners_[3 * t + static_cast<std::uint32_t>(k)]);
    cbounds.grow(centroids[t]);
  }
  nodes_[node].lo = bounds.lo;
  nodes_[node].hi = bounds.hi;
  const std::uint32_t count = end - begin;
  const auto make_leaf = [&] {
    nodes_[node].first = begin;
    nodes_[node].count = count;
  };
  // The depth cap bounds the traversal stack (one entry per level and one more).
  if (count <= static_cast<std::uint32_t>(kMaxLeafSize) || depth >= kMaxDepth) return make_leaf();
  const glm::vec3 extent = cbounds.hi - cbounds.lo;
  const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
  if (!(extent[axis] > 0.0f)) return make_leaf();  // all centroids coincide
  // Bin the centroids, then sweep the kSahBins - 1 split planes for the lowest SAH cost.
  std::array<Box, kSahBins> bin_box;
  std::array<std::uint32_t, kSahBins> bin_count{};
  const float scale = kSahBins / extent[axis];
  const auto bin_of = [&](std::uint32_t t) {
    return std::min(kSahBins - 1, static_cast<int>((centroids[t][axis] - cbounds.lo[axis]) * scale));
  };
  for (std::uint32_t i = begin; i < end; ++i) {
    const std::uint32_t t = order_[i];
    const auto b = static_cast<std::size_t>(bin_of(t));
    ++bin_count[b];
    for (int k = 0; k < 3; ++k) bin_box[b].grow(corners_[3 * t + static_cast<std::uint32_t>(k)]);
  }
  std::array<float, kSahBins> left_cost{};
  Box acc;
  std::uint32_t acc_n = 0;
  for (int b = 0; b < kSahBins - 1; ++b) {
    acc.grow(bin_box[static_cast<std::size_t>(b)]);
    acc_n += bin_count[static_cast<std::size_t>(b)];
    left_cost[static_cast<std::size_t>(b)] = acc.area() * float(acc_n);
  }
  acc = Box{};
  acc_n = 0;
  float best = INFINITY;
  int best_split = -1;
  for (int b = kSahBins - 1; b > 0; --b) {
    acc.grow(bin_box[static_cast<std::size_t>(b)]);
    acc_n += bin_count[static_cast<std::size_t>(b)];
    const float cost = left_cost[static_cast<std::size_t>(b - 1)] + acc.area() * float(acc_n);
    if (cost < best) {
      best = cost;
      best_split = b;
    }
  }
  // Leaf cost (intersecting all) against traversal + children, in units of one triangle test.
  const float leaf_cost = float(count) * bounds.area();
  if (best_split < 0 || (best >= leaf_cost && count <= 16)) return make_leaf();
  const auto mid_it = std::partition(order_.begin() + begin, order_.begin() + end,
                                     [&](std::uint32_t t) { return bin_of(t) < best_split; });
  auto mid = static_cast<std::uint32_t>(mid_it - order_.begin());
  if (mid == begin || mid == end) mid = begin + count / 2;  // cannot happen with non-empty sides; safe
  const auto left = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back({});
  nodes_.push_back({});
  nodes_[node].first = left;
  nodes_[node].count = 0;
  build(left, begin, mid, depth + 1, centroids);
  build(left + 1, mid, end, depth + 1, centroids);
}

std::optional<RayHit> Bvh::closest_hit(const Ray& ray) const {
  std::optional<RayHit> best;
  if (order_.empty()) return best;
  Ray r = ray;
  // A zero direction component would make (bound - origin) · inf a NaN where a box face passes through
  // the origin; a tiny component of the same sign keeps the slab test exact and finite.
  glm::vec3 d = r.direction;
  for (int k = 0; k < 3; ++k)
    if (std::abs(d[k]) < 1e-20f) d[k] = std::copysign(1e-20f, d[k]);
  const glm::vec3 inv_d = 1.0f / d;
  // Each entry keeps its box's entry distance: a subtree whose box starts beyond the closest hit so far
  // is skipped when popped.
  struct Entry {
    std::uint32_t node;
    float t_enter;
  };
  std::array<Entry, kMaxDepth + 2> stack;
  int sp = 0;
  const float t_root = hit_box(nodes_[0].lo, nodes_[0].hi, r.origin, inv_d, r.t_min, r.t_max);
  if (t_root == INFINITY) return best;
  stack[static_cast<std::size_t>(sp++)] = {0, t_root};
  while (sp > 0) {
    const Entry e = stack[static_cast<std::size_t>(--sp)];
    if (e.t_enter > r.t_max) continue;
    const Node& n = nodes_[e.node];
    if (n.count > 0) {
      for (std::uint32_t i = n.first; i < n.first + n.count; ++i) {
        const glm::vec3* c = &corners_[3 * static_cast<std::size_t>(i)];
        if (auto h = intersect_triangle(r, c[0], c[1], c[2])) {
          h->triangle = order_[i];
          r.t_max = h->t;
          best = h;
        }
      }
      continue;
    }
    const float tl = hit_box(nodes_[n.first].lo, nodes_[n.first].hi, r.origin, inv_d, r.t_min, r.t_max);
    const float tr =
        hit_box(nodes_[n.first + 1].lo, nodes_[n.first + 1].hi, r.origin, inv_d, r.t_min, r.t_max);
    // Push the far child first so the near one is visited first.
    const bool left_near = tl <= tr;
    const float t_near = left_near ? tl : tr, t_far = left_near ? tr : tl;
    const std::uint32_t near = left_near ? n.first : n.first + 1, far = left_near ? n.first + 1 : n.first;
    if (t_far != INFINITY) stack[static_cast<std::size_t>(sp++)] = {far, t_far};
    if (t_near != INFINITY) stack[static_cast<std::size_t>(sp++)] = {near, t_near};
  }
  return best;
}

}  // namespace mtp::render
