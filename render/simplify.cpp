#include "render/simplify.h"

#include <cmath>
#include <stdexcept>

#include <meshoptimizer.h>

namespace mtp::render {

Simplified simplify(const Mesh& mesh, double target_fraction, double target_error) {
  if (!(target_fraction > 0 && target_fraction <= 1))
    throw std::invalid_argument("simplify: the fraction of triangles kept must be in (0, 1]");
  if (!(target_error >= 0) || !std::isfinite(target_error))
    throw std::invalid_argument("simplify: the target error must be a finite number >= 0");
  if (target_fraction == 1.0 || mesh.indices.empty()) return {mesh, 0.0};
  const float* positions = &mesh.vertices.front().position.x;
  const std::size_t stride = sizeof(Vertex);
  // meshoptimizer's errors are relative to the mesh's extent: scale = its largest side.
  const float scale = meshopt_simplifyScale(positions, mesh.vertices.size(), stride);
  const std::size_t target_indices =
      3 * static_cast<std::size_t>(std::llround(target_fraction * double(mesh.triangle_count())));
  std::vector<unsigned int> indices(mesh.indices.size());
  float relative_error = 0;
  const float relative_target = scale > 0 ? static_cast<float>(target_error) / scale : 0.0f;
  const std::size_t n =
      meshopt_simplify(indices.data(), mesh.indices.data(), mesh.indices.size(), positions,
                       mesh.vertices.size(), stride, target_indices, relative_target, 0, &relative_error);
  indices.resize(n);
  Simplified out;
  out.error = double(relative_error) * double(scale);
  // Drop the vertices no triangle uses, keeping the rest in their order.
  std::vector<std::uint32_t> remap(mesh.vertices.size(), UINT32_MAX);
  for (unsigned int i : indices) remap[i] = 0;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v)
    if (remap[v] == 0) {
      remap[v] = static_cast<std::uint32_t>(out.mesh.vertices.size());
      out.mesh.vertices.push_back(mesh.vertices[v]);
    }
  out.mesh.indices.reserve(n);
  for (unsigned int i : indices) out.mesh.indices.push_back(remap[i]);
  return out;
}

}  // namespace mtp::render
