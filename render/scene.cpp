#include "render/scene.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "render/texture.h"

namespace mtp::render {

Scene benchmark_scene(int stacks, bool textured) {
  Scene s;
  Object o;
  o.mesh = uv_sphere(stacks);
  o.model = glm::rotate(glm::dmat4(1.0), glm::radians(20.0), glm::dvec3(1, 0, 0)) *
            glm::rotate(glm::dmat4(1.0), glm::radians(30.0), glm::dvec3(0, 1, 0));
  const glm::vec3 albedo(0.8f, 0.5f, 0.3f);
  o.material.ambient = 0.1f * albedo;
  o.material.diffuse = 0.8f * albedo;
  o.material.specular = glm::vec3(0.5f);
  o.material.shininess = 32.0f;
  if (textured) {
    o.material.texture = std::make_shared<const Texture>(benchmark_texture());
    o.material.uv_scale = {8.0f, 4.0f};
  }
  s.objects.push_back(std::move(o));
  s.lighting.ambient = glm::vec3(1.0f);
  s.lighting.directional.push_back({glm::vec3(glm::normalize(glm::dvec3(0.5, 0.7, 1.0))), glm::vec3(1.0f)});
  return s;
}

Scene backdrop_scene(int stacks) {
  Scene s = benchmark_scene(stacks, true);
  Object wall;
  wall.mesh = grid_plane(16);
  wall.model = glm::translate(glm::dmat4(1.0), glm::dvec3(0.0, 0.0, kBackdropZ)) *
               glm::scale(glm::dmat4(1.0), glm::dvec3(kBackdropHalfSize, kBackdropHalfSize, 1.0));
  const glm::vec3 albedo(0.4f, 0.6f, 0.8f);
  wall.material.ambient = 0.2f * albedo;
  wall.material.diffuse = 0.8f * albedo;
  wall.material.texture = std::make_shared<const Texture>(benchmark_texture());
  wall.material.uv_scale = {16.0f, 16.0f};
  s.objects.push_back(std::move(wall));
  return s;
}

Camera benchmark_camera(int width, int height) {
  const Projection p(Fov::symmetric_vertical(glm::radians(90.0), double(width) / height), width, height);
  Pose head;
  head.position = {0.0, 0.0, 1.5};
  return eye_camera(head, glm::dvec3(0.0), p, 0.1, 100.0);
}

}  // namespace mtp::render
