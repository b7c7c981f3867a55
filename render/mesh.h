// mesh.h: an indexed triangle mesh and the procedural meshes the tests and the benchmark draw.
//
// Models: vertices with position, unit normal and texture coordinate (interleaved, 32 bytes, floats, as
// the peer benchmark uploads them) and 32-bit triangle indices, counter-clockwise seen from the front.
// The UV sphere is scene-spec.md §1 exactly (values computed in double, stored as float, the 2·L
// zero-area pole triangles kept: setup rejects them). Ignores: tangents (bump mapping derives them),
// vertex colours, several materials per mesh (one mesh, one material; split an OBJ by material).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace mtp::render {

struct Vertex {
  glm::vec3 position{0.0f};
  glm::vec3 normal{0.0f, 0.0f, 1.0f};
  glm::vec2 uv{0.0f};
};
static_assert(sizeof(Vertex) == 32);

struct Mesh {
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;  // three per triangle
  std::size_t triangle_count() const { return indices.size() / 3; }
};

// The spec's UV sphere of radius 1 with `stacks` stacks and 2·stacks slices (50: 10k triangles,
// 158: 99 856, 500: 1M).
Mesh uv_sphere(int stacks);
// A square [-1, 1]² in the z = 0 plane facing +Z, split into 2·n² triangles, uv in [0, 1]².
Mesh grid_plane(int n);

}  // namespace mtp::render
