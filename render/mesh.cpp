#include "render/mesh.h"

#include <cmath>
#include <stdexcept>

namespace mtp::render {

Mesh uv_sphere(int stacks) {
  if (stacks < 1) throw std::invalid_argument("uv_sphere: stacks must be >= 1");
  const int S = stacks, L = 2 * stacks;
  constexpr double pi = 3.14159265358979323846;
  Mesh m;
  m.vertices.reserve(static_cast<std::size_t>(S + 1) * (L + 1));
  for (int i = 0; i <= S; ++i) {
    for (int j = 0; j <= L; ++j) {
      const double theta = pi * i / S, phi = 2.0 * pi * j / L;
      const double nx = std::sin(theta) * std::sin(phi), ny = std::cos(theta),
                   nz = std::sin(theta) * std::cos(phi);
      const glm::vec3 n(static_cast<float>(nx), static_cast<float>(ny), static_cast<float>(nz));
      m.vertices.push_back(
          {n, n, glm::vec2(static_cast<float>(double(j) / L), static_cast<float>(double(i) / S))});
    }
  }
  m.indices.reserve(static_cast<std::size_t>(6) * S * L);
  for (int i = 0; i < S; ++i) {
    for (int j = 0; j < L; ++j) {
      const auto id = [L](int r, int c) { return static_cast<std::uint32_t>(r * (L + 1) + c); };
      const std::uint32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
    }
  }
  return m;
}

Mesh grid_plane(int n) {
  if (n < 1) throw std::invalid_argument("grid_plane: n must be >= 1");
  Mesh m;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const float u = float(j) / n, v = float(i) / n;
      m.vertices.push_back({{2 * u - 1, 2 * v - 1, 0}, {0, 0, 1}, {u, v}});
    }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const auto a = static_cast<std::uint32_t>(i * (n + 1) + j), b = a + 1, c = a + n + 2, d = a + n + 1;
      m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
    }
  return m;
}

}  // namespace mtp::render
