// ray_caster.h: the independent reference renderer: one primary ray per pixel through a BVH.
//
// Models: LaValle §7.1's ray casting: a ray from the eye through each pixel centre (x + 0.5, y + 0.5),
// y up, in the camera's projection (scene-spec.md §8), the closest hit over all objects' world-space
// triangles (bvh.h: SAH BVH collapsed to 4-wide, Möller–Trumbore, two-sided; the rays of each
// 4×4 pixel block traced together as one packet), shaded by shading.h with the hit's
// barycentric interpolation of world position, normal and uv, exactly what the rasterizer
// interpolates. It shares only the scene, the camera and the shading equation with the rasterizer, so
// agreement between the two checks clipping, setup, fill rule, interpolation and depth testing.
// Ignores: shadows and secondary rays, antialiasing, texture LOD (a ray has no screen-space
// derivatives here: textures are sampled bilinearly from level 0).
#pragma once

#include <optional>
#include <vector>

#include "render/bvh.h"
#include "render/camera.h"
#include "render/image.h"
#include "render/scene.h"

namespace mtp::render {

class RayCaster {
 public:
  explicit RayCaster(const Scene& scene);  // builds the BVH over the scene's world-space triangles

  // The colour seen along a world-space ray; the scene's clear colour on a miss.
  Rgba8 trace(const Ray& ray, const glm::vec3& eye) const;
  // The image of width × height pixels (the camera's projection scaled to that size).
  ColorImage render(const Camera& camera) const;
  // Which pixels a ray hits (true) — the coverage the rasterizer must match away from silhouettes.
  std::vector<bool> hit_mask(const Camera& camera) const;
  const Bvh& bvh() const { return bvh_; }

 private:
  struct TriangleRef {
    std::uint32_t object;
    std::uint32_t v[3];  // indices into the world-space vertex arrays
  };
  // The colour of a hit (shading.h), the clear colour for none.
  Rgba8 shade_hit(const std::optional<RayHit>& hit, const glm::vec3& eye) const;
  const Scene& scene_;
  std::vector<glm::vec3> world_, normal_;
  std::vector<glm::vec2> uv_;
  std::vector<TriangleRef> tris_;
  Bvh bvh_;
  static Bvh build(const Scene& scene, std::vector<glm::vec3>& world, std::vector<glm::vec3>& normal,
                   std::vector<glm::vec2>& uv, std::vector<TriangleRef>& tris);
};

}  // namespace mtp::render
