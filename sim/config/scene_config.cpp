#include "sim/config/scene_config.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <stdexcept>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "render/obj_loader.h"
#include "render/texture.h"
#include "sim/core/pose.h"

namespace mtp::sim {
namespace {

using config::Range;

enum class LightKind { directional, point };
constexpr EnumNames<LightKind, 2> kLightKindNames{
    {{LightKind::directional, "directional"}, {LightKind::point, "point"}}};

std::vector<double> triple(const glm::dvec3& v) {
  return {v.x, v.y, v.z};
}
// A float default as the decimal it was written as (0.1f reads 0.1, not 0.1000000015).
double decimal(float f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.7g", double(f));
  return std::strtod(buf, nullptr);
}
glm::dvec3 vec_of(const std::vector<double>& v) {
  return {v[0], v[1], v[2]};
}

// An array of three numbers, each within r.
glm::dvec3 read_triple(const config::Table& t, std::string_view key, const glm::dvec3& def, Range r,
                       std::string_view doc) {
  return vec_of(t.get_doubles(key, triple(def), 3, r, doc));
}

// The model matrix M = T · Rz · Ry · Rx · S: scaled, turned about X, then Y, then Z (fixed axes, as
// Blender's XYZ Euler), then moved.
glm::dmat4 read_transform(const config::Table& t) {
  const glm::dvec3 translation = read_triple(t, "translation", glm::dvec3(0.0), Range::closed(-1e6, 1e6),
                                             "where the mesh's origin goes, metres (world: +X right, +Y up, "
                                             "the default view along -Z)");
  const glm::dvec3 rotation =
      read_triple(t, "rotation_deg", glm::dvec3(0.0), Range::closed(-360, 360),
                  "degrees about the X, then the Y, then the Z axis (fixed axes: M = T Rz Ry Rx S)");
  const glm::dvec3 scale = read_triple(t, "scale", glm::dvec3(1.0), Range{0.0, 1e6, true, false},
                                       "scale along the mesh's X, Y, Z");
  glm::dmat4 m = glm::translate(glm::dmat4(1.0), translation);
  m = glm::rotate(m, deg_to_rad(rotation.z), glm::dvec3(0, 0, 1));
  m = glm::rotate(m, deg_to_rad(rotation.y), glm::dvec3(0, 1, 0));
  m = glm::rotate(m, deg_to_rad(rotation.x), glm::dvec3(1, 0, 0));
  return glm::scale(m, scale);
}

// A mesh's material, its texture's path (empty for none) aside.
render::Material read_material(const config::Table& t, std::filesystem::path& texture) {
  const render::Material def;
  render::Material m;
  const glm::dvec3 albedo =
      read_triple(t, "albedo", glm::dvec3(1.0), Range::closed(0, 1),
                  "the surface's colour (RGB, linear 0..1); ambient and diffuse scale it");
  const double ambient = t.get_double("ambient", decimal(def.ambient.x), Range::closed(0, 1),
                                      "the ambient reflectance, as a share of albedo (eq. 7.5)");
  const double diffuse = t.get_double("diffuse", decimal(def.diffuse.x), Range::closed(0, 1),
                                      "the diffuse (Lambert) reflectance, as a share of albedo");
  const double specular = t.get_double("specular", decimal(def.specular.x), Range::closed(0, 1),
                                       "the specular (Blinn-Phong) reflectance, white");
  m.shininess = static_cast<float>(
      t.get_double("shininess", decimal(def.shininess), Range::closed(0, 1e4), "the Blinn-Phong exponent x"));
  m.ambient = glm::vec3(ambient * albedo);
  m.diffuse = glm::vec3(diffuse * albedo);
  m.specular = glm::vec3(static_cast<float>(specular));
  texture =
      t.get_path("texture", "",
                 "an image (PNG, EXR) modulating ambient and diffuse, v = 0 at its bottom row; relative "
                 "to this file's folder; \"\" = none");
  const std::vector<double> uv =
      t.get_doubles("uv_scale", {def.uv_scale.x, def.uv_scale.y}, 2, Range{0.0, 1e6, true, false},
                    "the texture coordinate is uv_scale times the mesh's uv (the texture repeats)");
  if (texture.empty() && t.has("uv_scale")) t.fail("uv_scale", "applies only with a texture");
  m.uv_scale = glm::vec2(static_cast<float>(uv[0]), static_cast<float>(uv[1]));
  return m;
}

struct MeshReading {
  config::Table table;
  std::filesystem::path path, texture;
  glm::dmat4 model{1.0};
  render::Material material;
};

MeshReading read_mesh(const config::Table& t) {
  MeshReading r{t,
                t.require_path("path", "a Wavefront OBJ file (v, vt, vn, f); relative to this file's folder"),
                {},
                {},
                {}};
  r.model = read_transform(t);
  r.material = read_material(t, r.texture);
  return r;
}

render::Lighting read_lights(const config::Table& scene) {
  render::Lighting l;
  l.ambient = glm::vec3(read_triple(scene, "ambient_light", glm::dvec3(l.ambient), Range::closed(0, 1e3),
                                    "the ambient light I_a (RGB): what each mesh's ambient share reflects"));
  for (const config::Table& t : scene.tables("light")) {
    const LightKind kind = t.get_enum("kind", LightKind::directional, kLightKindNames,
                                      "directional: from one direction at infinity; point: from a position "
                                      "(no fall-off, as in the book)");
    const glm::dvec3 intensity =
        read_triple(t, "intensity", glm::dvec3(1.0), Range::closed(0, 1e3), "the light's intensity I (RGB)");
    const std::string_view other = kind == LightKind::directional ? "position" : "direction";
    if (t.has(other))
      t.fail(other, std::string("applies only with kind = \"") +
                        (kind == LightKind::directional ? "point" : "directional") + "\"");
    if (kind == LightKind::directional) {
      const auto when = t.applies_when("kind = \"directional\"");
      const glm::dvec3 d = read_triple(t, "direction", glm::dvec3(render::DirectionalLight{}.to_light),
                                       Range::closed(-1e6, 1e6), "towards the light (any length > 0)");
      if (!(glm::length(d) > 1e-12)) t.fail("direction", "must not be zero");
      l.directional.push_back({glm::vec3(glm::normalize(d)), glm::vec3(intensity)});
    } else {
      const auto when = t.applies_when("kind = \"point\"");
      const glm::dvec3 p = read_triple(t, "position", glm::dvec3(render::PointLight{}.position),
                                       Range::closed(-1e6, 1e6), "the light's position, metres");
      l.point.push_back({glm::vec3(p), glm::vec3(intensity)});
    }
  }
  return l;
}

// The clear colour, 8-bit RGB as the framebuffer stores it.
render::Rgba8 read_clear_colour(const config::Table& scene) {
  const render::Rgba8 def = render::Scene{}.clear_color;
  const std::vector<double> c = scene.get_doubles(
      "clear_color", {double(def.r), double(def.g), double(def.b)}, 3, Range::closed(0, 255),
      "RGB (8-bit integers) where nothing is drawn; not with a photosphere");
  for (const double v : c)
    if (v != std::floor(v)) scene.fail("clear_color", "each of R, G, B is an integer 0..255");
  return render::Rgba8(static_cast<std::uint8_t>(c[0]), static_cast<std::uint8_t>(c[1]),
                       static_cast<std::uint8_t>(c[2]), 255);
}

struct PhotosphereReading {
  config::Table table;
  std::filesystem::path path;
  render::PhotosphereLayout layout;
};

std::optional<PhotosphereReading> read_photosphere(const config::Table& scene) {
  const auto t = scene.optional_table("photosphere");
  if (!t) return std::nullopt;
  PhotosphereReading r{
      *t,
      t->require_path("path",
                      "the panorama at infinity, shown where nothing is drawn (PNG, EXR); "
                      "relative to this file's folder"),
      t->get_enum("layout", render::PhotosphereLayout::equirect, render::kPhotosphereLayoutNames,
                  "equirect: longitude across (the view axis -Z at the centre, +X at 3/4), "
                  "latitude down; cube: six square faces side by side, +X -X +Y -Y +Z -Z, "
                  "OpenGL's face orientation")};
  if (scene.has("clear_color"))
    scene.fail("clear_color", "does not apply with a [scene.photosphere] (it covers every direction)");
  return r;
}

struct PresetReading {
  ScenePreset preset = ScenePreset::none;
  int stacks = 158;
  bool textured = false;
};

PresetReading read_preset(const config::Table& scene) {
  PresetReading r;
  r.preset = scene.get_enum("preset", r.preset, kScenePresetNames,
                            "none: only what the tables below add; benchmark: scene-spec.md's lit UV sphere "
                            "at the origin (the eye at z = 1.5 m sees it); backdrop: the textured sphere "
                            "before a textured wall at z = -2.5 m");
  if (r.preset == ScenePreset::none) {
    for (const std::string_view k : {"stacks", "textured"})
      if (scene.has(k)) scene.fail(k, "applies only with preset = \"benchmark\" or \"backdrop\"");
    return r;
  }
  const auto when = scene.applies_when("preset = \"benchmark\" or \"backdrop\"");
  r.stacks = static_cast<int>(scene.get_int("stacks", r.stacks, Range::closed(2, 2000),
                                            "the sphere's stacks: 4 stacks^2 triangles (50: 10k, 158: 100k, "
                                            "500: 1M)"));
  if (r.preset == ScenePreset::backdrop) {
    if (scene.has("textured")) scene.fail("textured", "applies only with preset = \"benchmark\"");
    return r;
  }
  const auto textured = scene.applies_when("preset = \"benchmark\"");
  r.textured = scene.get_bool("textured", r.textured, "the sphere carries the spec's checker texture");
  return r;
}

// The meshes' files read, each once, their errors located at the key naming them.
void load_meshes(const std::vector<MeshReading>& meshes, render::Scene& s) {
  std::map<std::filesystem::path, std::shared_ptr<const render::Mesh>> obj;
  std::map<std::filesystem::path, std::shared_ptr<const render::Texture>> tex;
  for (const MeshReading& m : meshes) {
    render::Object o;
    auto& mesh = obj[m.path];
    try {
      if (!mesh) mesh = std::make_shared<const render::Mesh>(render::load_obj(m.path));
    } catch (const std::exception& e) {
      m.table.fail("path", e.what());
    }
    if (mesh->triangle_count() == 0)
      m.table.fail("path", m.path.string() + ": holds no triangle (no f line)");
    o.mesh = *mesh;
    o.model = m.model;
    o.material = m.material;
    if (!m.texture.empty()) {
      auto& t = tex[m.texture];
      try {
        if (!t) t = std::make_shared<const render::Texture>(render::read_texture(m.texture));
      } catch (const std::exception& e) {
        m.table.fail("texture", e.what());
      }
      o.material.texture = t;
    }
    s.objects.push_back(std::move(o));
  }
}

void add_input(std::vector<std::filesystem::path>& inputs, const std::filesystem::path& p) {
  if (std::find(inputs.begin(), inputs.end(), p) == inputs.end()) inputs.push_back(p);
}

}  // namespace

std::optional<SceneReading> read_scene(const config::Table& root) {
  const auto table = root.optional_table("scene");
  if (!table) return std::nullopt;
  const config::Table& scene = *table;
  const PresetReading preset = read_preset(scene);
  const render::Lighting lights = read_lights(scene);
  const render::Rgba8 clear = read_clear_colour(scene);
  const std::optional<PhotosphereReading> photosphere = read_photosphere(scene);
  std::vector<MeshReading> meshes;
  for (const config::Table& t : scene.tables("mesh")) meshes.push_back(read_mesh(t));

  SceneReading r;
  for (const MeshReading& m : meshes) {
    add_input(r.inputs, m.path);
    if (!m.texture.empty()) add_input(r.inputs, m.texture);
  }
  if (photosphere) add_input(r.inputs, photosphere->path);
  r.load = [preset, lights, clear, photosphere, meshes]() -> std::shared_ptr<const render::Scene> {
    render::Scene s;
    if (preset.preset == ScenePreset::benchmark) s = render::benchmark_scene(preset.stacks, preset.textured);
    if (preset.preset == ScenePreset::backdrop) s = render::backdrop_scene(preset.stacks);
    s.lighting.ambient = lights.ambient;
    s.lighting.directional.insert(s.lighting.directional.end(), lights.directional.begin(),
                                  lights.directional.end());
    s.lighting.point.insert(s.lighting.point.end(), lights.point.begin(), lights.point.end());
    s.clear_color = clear;
    load_meshes(meshes, s);
    if (photosphere) {
      try {
        s.photosphere = std::make_shared<const render::Photosphere>(
            render::Photosphere::load(photosphere->path, photosphere->layout));
      } catch (const std::exception& e) {
        photosphere->table.fail("path", e.what());
      }
    }
    return std::make_shared<const render::Scene>(std::move(s));
  };
  return r;
}

std::string describe_scene(const render::Scene& scene) {
  std::size_t triangles = 0;
  for (const render::Object& o : scene.objects) triangles += o.mesh.triangle_count();
  const std::size_t lights = scene.lighting.directional.size() + scene.lighting.point.size();
  const auto plural = [](std::size_t n, const char* word) {
    return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
  };
  std::string out = plural(scene.objects.size(), "object") + ", " + plural(triangles, "triangle") + ", " +
                    plural(lights, "light");
  if (const auto& p = scene.photosphere) {
    const render::ColorImage img = p->image(0);
    out += ", photosphere " + std::string(name_of(render::kPhotosphereLayoutNames, p->layout())) + " " +
           std::to_string(img.width) + " x " + std::to_string(img.height) +
           (p->layout() == render::PhotosphereLayout::cube ? " per face" : "");
  }
  return out;
}

}  // namespace mtp::sim
