// scene.h: what a frame draws (objects, materials, lights, clear colour), and the benchmark scene.
//
// Models: a list of objects, each a mesh with a model matrix and one material, lit by one Lighting
// (shading.h); normals go through the inverse transpose of the model's upper 3×3; behind them the clear
// colour or a photosphere (photosphere.h). The benchmark scene and camera are scene-spec.md §1–§5 exactly;
// backdrop_scene puts a wall behind it.
// Ignores: scene graphs, animation, instancing.
// Source: scene-spec.md §1–§5.
#pragma once

#include <memory>
#include <vector>

#include <glm/mat4x4.hpp>

#include "render/camera.h"
#include "render/image.h"
#include "render/mesh.h"
#include "render/photosphere.h"
#include "render/shading.h"

namespace mtp::render {

struct Object {
  Mesh mesh;
  glm::dmat4 model{1.0};
  Material material;
};

struct Scene {
  std::vector<Object> objects;
  Lighting lighting;
  Rgba8 clear_color{26, 26, 38, 255};  // (0.1, 0.1, 0.15, 1) as RGBA8
  // Drawn where no object is (instead of the clear colour) by both renderers; null = none.
  std::shared_ptr<const Photosphere> photosphere;
};

// The spec's scene with the UV sphere of `stacks` stacks (50, 158, 500), optionally textured:
// M = Rx(20°)·Ry(30°), the directional light towards normalize(0.5, 0.7, 1), albedo (0.8, 0.5, 0.3) with
// 0.1 ambient, 0.8 diffuse and 0.5 specular at shininess 32, the optional checker texture at uv·(8, 4).
Scene benchmark_scene(int stacks, bool textured);
// The spec's scene (textured sphere) in front of a textured wall facing the eye 4 m away (the plane
// z = −2.5, kBackdropHalfSize m from its centre to each side, the spec's checker at uv·(16, 16)): depth
// variety for the positional warp, whose holes open where the near sphere uncovers the far wall.
inline constexpr double kBackdropZ = -2.5, kBackdropHalfSize = 8.0;
Scene backdrop_scene(int stacks);
// The spec's camera for a width × height image: the eye at (0, 0, 1.5), a 90° vertical FOV, near 0.1 and
// far 100.
Camera benchmark_camera(int width, int height);

}  // namespace mtp::render
