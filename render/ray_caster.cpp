#include "render/ray_caster.h"

#include <algorithm>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/mat3x3.hpp>

#include "render/normal_mapping.h"
#include "render/texture.h"

namespace mtp::render {

Bvh RayCaster::build(const Scene& scene, std::vector<glm::vec3>& world, std::vector<glm::vec3>& normal,
                     std::vector<glm::vec2>& uv, std::vector<TriangleRef>& tris) {
  std::vector<glm::vec3> corners;
  for (std::uint32_t o = 0; o < scene.objects.size(); ++o) {
    const Object& obj = scene.objects[o];
    const auto base = static_cast<std::uint32_t>(world.size());
    const glm::mat3 nm(glm::inverseTranspose(glm::dmat3(obj.model)));
    const glm::mat4 model(obj.model);
    for (const Vertex& v : obj.mesh.vertices) {
      world.push_back(glm::vec3(model * glm::vec4(v.position, 1.0f)));
      normal.push_back(nm * v.normal);
      uv.push_back(v.uv);
    }
    for (std::size_t f = 0; f + 2 < obj.mesh.indices.size(); f += 3) {
      TriangleRef t{
          o, {base + obj.mesh.indices[f], base + obj.mesh.indices[f + 1], base + obj.mesh.indices[f + 2]}};
      for (auto i : t.v) corners.push_back(world[i]);
      tris.push_back(t);
    }
  }
  return Bvh(std::move(corners));
}

RayCaster::RayCaster(const Scene& scene) : scene_(scene), bvh_(build(scene, world_, normal_, uv_, tris_)) {}

Rgba8 RayCaster::trace(const Ray& ray, const glm::vec3& eye) const {
  const std::optional<RayHit> hit = bvh_.closest_hit(ray);
  return hit ? shade_hit(*hit, eye) : background(glm::dvec3(ray.direction));
}

Rgba8 RayCaster::background(const glm::dvec3& direction) const {
  return scene_.photosphere ? scene_.photosphere->colour(direction) : scene_.clear_color;
}

Rgba8 RayCaster::shade_hit(const RayHit& hit, const glm::vec3& eye) const {
  const TriangleRef& t = tris_[hit.triangle];
  const float w0 = 1.0f - hit.u - hit.v;
  const auto mix = [&](const auto& a) { return w0 * a[t.v[0]] + hit.u * a[t.v[1]] + hit.v * a[t.v[2]]; };
  const Material& m = scene_.objects[t.object].material;
  const glm::vec3 p = mix(world_);
  glm::vec3 n = glm::normalize(mix(normal_));
  glm::vec3 tex(1.0f);
  const glm::vec2 uv = mix(uv_);
  if (m.texture) tex = glm::vec3(m.texture->bilinear(0, uv * m.uv_scale));
  if (m.normal_map || m.bump_map) {
    const glm::vec2 k = m.uv_scale;
    n = surface_normal(m, n, uv,
                       surface_derivatives(world_[t.v[0]], world_[t.v[1]], world_[t.v[2]], uv_[t.v[0]] * k,
                                           uv_[t.v[1]] * k, uv_[t.v[2]] * k));
  }
  const glm::vec3 c = shade(m, scene_.lighting, p, n, eye, tex);
  const auto q = [](float v) { return static_cast<std::uint8_t>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f); };
  return Rgba8(q(c.r), q(c.g), q(c.b), 255);
}

namespace {

// Calls f(x, y, hit) for every pixel, tracing blocks of kPacketBlock × kPacketBlock pixels together
// (Bvh::closest_hits); a block cut by the image's edge has fewer rays.
template <class F>
void for_each_hit(const Bvh& bvh, const Camera& camera, F&& f) {
  constexpr int kPacketBlock = 4;
  static_assert(kPacketBlock * kPacketBlock == kPacketSize, "a packet is a square pixel block");
  const int W = camera.projection.width(), H = camera.projection.height();
  const glm::vec3 eye(camera.position());
  for (int y0 = 0; y0 < H; y0 += kPacketBlock)
    for (int x0 = 0; x0 < W; x0 += kPacketBlock) {
      Ray rays[kPacketSize];
      int px[kPacketSize], py[kPacketSize], n = 0;
      for (int dy = 0; dy < kPacketBlock; ++dy)
        for (int dx = 0; dx < kPacketBlock; ++dx) {
          const int x = x0 + dx, y = y0 + dy;
          if (x >= W || y >= H) continue;
          rays[n] = Ray{eye, glm::vec3(camera.ray_direction({x + 0.5, y + 0.5})), 0.0f, 3.0e38f};
          px[n] = x;
          py[n++] = y;
        }
      std::optional<RayHit> hits[kPacketSize];
      bvh.closest_hits(rays, n, hits);
      for (int i = 0; i < n; ++i) f(px[i], py[i], hits[i]);
    }
}

}  // namespace

ColorImage RayCaster::render(const Camera& camera) const {
  ColorImage img(camera.projection.width(), camera.projection.height());
  const glm::vec3 eye(camera.position());
  const PixelDirections directions(camera, img.width, img.height);  // the rasterizer's, for a miss
  for_each_hit(bvh_, camera, [&](int x, int y, const std::optional<RayHit>& hit) {
    img.at(x, y) = hit ? shade_hit(*hit, eye) : background(directions.at(x, y));
  });
  return img;
}

std::vector<bool> RayCaster::hit_mask(const Camera& camera) const {
  const int W = camera.projection.width(), H = camera.projection.height();
  std::vector<bool> mask(static_cast<std::size_t>(W) * H);
  for_each_hit(bvh_, camera, [&](int x, int y, const std::optional<RayHit>& hit) {
    mask[static_cast<std::size_t>(y) * W + x] = hit.has_value();
  });
  return mask;
}

}  // namespace mtp::render
