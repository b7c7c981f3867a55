// ray_caster.h: the independent reference renderer: one primary ray per pixel through a BVH.
//
// Models: ray casting: a ray from the eye through each pixel centre, the closest hit over all objects'
// world-space triangles (bvh.h), shaded by shading.h at the hit's barycentric interpolation of what the
// rasterizer interpolates; it shares only the scene, camera and shading with the rasterizer, so agreement
// checks clipping, setup, fill rule, interpolation and depth testing.
// Ignores: shadows and secondary rays, antialiasing, texture LOD (textures are sampled from level 0).
// Source: the book's §7.1; scene-spec.md §8; docs/models.md, "Ray casting and the Möller–Trumbore test".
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

  // The colour seen along a world-space ray; on a miss the scene's photosphere along it, or its clear colour.
  Rgba8 trace(const Ray& ray, const glm::vec3& eye) const;
  // The image of width × height pixels (the camera's projection scaled to that size): one ray through
  // each pixel centre (x + 0.5, y + 0.5), y up, the rays of each 4×4 pixel block traced as one packet.
  // Textures are sampled bilinearly from level 0 (a ray has no screen-space derivatives here). A ray that
  // hits nothing shows the photosphere along the pixel centre's direction as the rasterizer draws it
  // (PixelDirections, photosphere.h).
  ColorImage render(const Camera& camera) const;
  // Which pixels a ray hits (true) — the coverage the rasterizer must match away from silhouettes.
  std::vector<bool> hit_mask(const Camera& camera) const;
  const Bvh& bvh() const { return bvh_; }

 private:
  struct TriangleRef {
    std::uint32_t object;
    std::uint32_t v[3];  // indices into the world-space vertex arrays
  };
  // The colour of a hit (shading.h).
  Rgba8 shade_hit(const RayHit& hit, const glm::vec3& eye) const;
  // What a miss along a world-space direction shows: the photosphere there, else the clear colour.
  Rgba8 background(const glm::dvec3& direction) const;
  const Scene& scene_;
  std::vector<glm::vec3> world_, normal_;
  std::vector<glm::vec2> uv_;
  std::vector<TriangleRef> tris_;
  Bvh bvh_;
  static Bvh build(const Scene& scene, std::vector<glm::vec3>& world, std::vector<glm::vec3>& normal,
                   std::vector<glm::vec2>& uv, std::vector<TriangleRef>& tris);
};

}  // namespace mtp::render
