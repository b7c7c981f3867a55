// Tests of sim/config/scene_config.h: [scene] read, checked, and loaded from its files.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include <glm/geometric.hpp>

#include "render/image.h"
#include "render/rasterizer.h"
#include "render/texture.h"
#include "sim/config/config.h"
#include "sim/config/experiment_config.h"
#include "sim/config/scene_config.h"
#include "test_support.h"

using namespace mtp;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

// One triangle in the z = 0 plane with texture coordinates, counter-clockwise seen from +Z.
constexpr const char* kTriangleObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n";

// An experiment in dir/exp.toml with `scene` as its [scene] part.
sim::ExperimentSpec load_scene(const fs::path& dir, const std::string& scene) {
  return sim::load_experiment(test::write_text(dir / "exp.toml", "[experiment]\nduration_s = 1\n" + scene));
}

std::string error_of(const fs::path& dir, const std::string& scene) {
  try {
    load_scene(dir, scene);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("An experiment without [scene] has no scene, and an empty [scene] is one of nothing", "[config]") {
  test::ScratchDir dir("scene_none");
  CHECK(load_scene(dir.path(), "").scene == nullptr);
  const auto spec = load_scene(dir.path(), "[scene]\n");
  REQUIRE(spec.scene);
  CHECK(spec.scene->objects.empty());
  CHECK(spec.scene->clear_color == render::Scene{}.clear_color);
  CHECK(spec.scene->photosphere == nullptr);
}

TEST_CASE("A [scene] preset is scene-spec.md's benchmark scene, drawn to the same image", "[config]") {
  test::ScratchDir dir("scene_preset");
  const auto [preset, keys, objects] = GENERATE(table<std::string, std::string, std::size_t>({
      {"benchmark", "stacks = 50\n", 1},
      {"benchmark", "stacks = 50\ntextured = true\n", 1},
      {"backdrop", "stacks = 50\n", 2},
  }));
  const auto spec = load_scene(dir.path(), "[scene]\npreset = \"" + preset + "\"\n" + keys);
  REQUIRE(spec.scene);
  REQUIRE(spec.scene->objects.size() == objects);
  const render::Scene want = preset == "backdrop"
                                 ? render::backdrop_scene(50)
                                 : render::benchmark_scene(50, keys.find("textured") != std::string::npos);
  CHECK(spec.scene->objects[0].mesh.triangle_count() == 10000);
  const render::Camera cam = render::benchmark_camera(120, 100);
  CHECK(render::render_frame(*spec.scene, cam, 120, 100).pixels ==
        render::render_frame(want, cam, 120, 100).pixels);
}

TEST_CASE("A mesh is scaled, turned about X, then Y, then Z, then moved", "[config]") {
  test::ScratchDir dir("scene_transform");
  test::write_text(dir.path() / "t.obj", kTriangleObj);
  const auto spec = load_scene(dir.path(),
                               "[scene]\n[[scene.mesh]]\npath = \"t.obj\"\ntranslation = [1, 2, 3]\n"
                               "rotation_deg = [90, 90, 0]\nscale = [2, 2, 2]\n");
  REQUIRE(spec.scene->objects.size() == 1);
  const glm::dmat4& m = spec.scene->objects[0].model;
  // (0, 1, 0) scaled to (0, 2, 0); Rx(90°) takes it to (0, 0, 2), Ry(90°) to (2, 0, 0); moved: (3, 2, 3).
  // Turned about Y first it would end at (1, 2, 5).
  const glm::dvec3 p(m * glm::dvec4(0, 1, 0, 1));
  CHECK(glm::length(p - glm::dvec3(3, 2, 3)) < 1e-12);
  // (1, 0, 0): scaled (2, 0, 0), Rx leaves it, Ry(90°) takes it to (0, 0, -2): (1, 2, 1).
  CHECK(glm::length(glm::dvec3(m * glm::dvec4(1, 0, 0, 1)) - glm::dvec3(1, 2, 1)) < 1e-12);
  // Roll about Z last: (1, 0, 0) by Rz(90°) is (0, 1, 0).
  const auto z =
      load_scene(dir.path(), "[scene]\n[[scene.mesh]]\npath = \"t.obj\"\nrotation_deg = [0, 0, 90]\n");
  CHECK(glm::length(glm::dvec3(z.scene->objects[0].model * glm::dvec4(1, 0, 0, 1)) - glm::dvec3(0, 1, 0)) <
        1e-12);
}

TEST_CASE(
    "A mesh's material takes its albedo's shares, and its texture is the image with v = 0 at the bottom",
    "[config]") {
  test::ScratchDir dir("scene_material");
  fs::create_directories(dir.path() / "assets");
  test::write_text(dir.path() / "assets" / "t.obj", kTriangleObj);
  render::ColorImage img(4, 2, render::Rgba8(10, 20, 30, 255));
  img.at(3, 0) = render::Rgba8(200, 100, 50, 255);  // bottom row, right
  write_image(dir.path() / "assets" / "tex.png", img);
  // Paths are relative to the config's folder, wherever the run starts.
  const auto spec = load_scene(dir.path(),
                               "[scene]\n[[scene.mesh]]\npath = \"assets/t.obj\"\nalbedo = [0.5, 0.25, 1]\n"
                               "ambient = 0.2\ndiffuse = 0.6\nspecular = 0.3\nshininess = 8\n"
                               "texture = \"assets/tex.png\"\nuv_scale = [2, 3]\n"
                               "[[scene.mesh]]\npath = \"assets/t.obj\"\n");
  REQUIRE(spec.scene->objects.size() == 2);
  const render::Material& m = spec.scene->objects[0].material;
  CHECK(m.ambient == glm::vec3(0.2 * 0.5, 0.2 * 0.25, 0.2 * 1.0));
  CHECK(m.diffuse == glm::vec3(0.6 * 0.5, 0.6 * 0.25, 0.6 * 1.0));
  CHECK(m.specular == glm::vec3(0.3f));
  CHECK(m.shininess == 8.0f);
  CHECK(m.uv_scale == glm::vec2(2, 3));
  REQUIRE(m.texture);
  const render::MipLevel& l0 = m.texture->level(0);
  REQUIRE(l0.width == 4);
  REQUIRE(l0.height == 2);
  CHECK(l0.texels[3] == (200u | 100u << 8 | 50u << 16 | 255u << 24));  // v = 0: the image's bottom row
  CHECK(l0.texels[4 + 3] == (10u | 20u << 8 | 30u << 16 | 255u << 24));
  // The defaults are render::Material's.
  const render::Material& d = spec.scene->objects[1].material;
  const render::Material def;
  CHECK(d.ambient == def.ambient);
  CHECK(d.diffuse == def.diffuse);
  CHECK(d.specular == def.specular);
  CHECK(d.shininess == def.shininess);
  CHECK_FALSE(d.texture);
  // Files read are the run's inputs (a results folder may not hold them), each once.
  CHECK(std::count(spec.inputs.begin(), spec.inputs.end(),
                   (dir.path() / "assets" / "t.obj").lexically_normal()) == 1);
  CHECK(std::count(spec.inputs.begin(), spec.inputs.end(),
                   (dir.path() / "assets" / "tex.png").lexically_normal()) == 1);
}

TEST_CASE("[scene] lights, ambient light, clear colour and photosphere are the scene's", "[config]") {
  test::ScratchDir dir("scene_lights");
  write_image(dir.path() / "sky.png", render::ColorImage(12, 2, render::Rgba8(1, 2, 3, 255)));
  const auto spec =
      load_scene(dir.path(),
                 "[scene]\nambient_light = [0.5, 0.5, 0.25]\n[[scene.light]]\ndirection = [0, 2, 0]\n"
                 "intensity = [0.5, 1, 2]\n[[scene.light]]\nkind = \"point\"\nposition = [1, 2, 3]\n"
                 "[scene.photosphere]\npath = \"sky.png\"\nlayout = \"cube\"\n");
  const render::Lighting& l = spec.scene->lighting;
  CHECK(l.ambient == glm::vec3(0.5f, 0.5f, 0.25f));
  REQUIRE(l.directional.size() == 1);
  CHECK(l.directional[0].to_light == glm::vec3(0, 1, 0));  // normalised
  CHECK(l.directional[0].intensity == glm::vec3(0.5f, 1, 2));
  REQUIRE(l.point.size() == 1);
  CHECK(l.point[0].position == glm::vec3(1, 2, 3));
  CHECK(l.point[0].intensity == glm::vec3(1));
  REQUIRE(spec.scene->photosphere);
  CHECK(spec.scene->photosphere->layout() == render::PhotosphereLayout::cube);
  CHECK(spec.scene->photosphere->images() == 6);
  CHECK(sim::describe_scene(*spec.scene) ==
        "0 objects, 0 triangles, 2 lights, photosphere cube 2 x 2 per face");
  // A preset's objects and lights come first, those listed after them.
  test::write_text(dir.path() / "t.obj", kTriangleObj);
  const auto both =
      load_scene(dir.path(),
                 "[scene]\npreset = \"benchmark\"\nstacks = 50\n[[scene.mesh]]\npath = \"t.obj\"\n"
                 "[[scene.light]]\ndirection = [1, 0, 0]\n");
  REQUIRE(both.scene->objects.size() == 2);
  CHECK(both.scene->objects[0].mesh.triangle_count() == 10000);
  CHECK(both.scene->objects[1].mesh.triangle_count() == 1);
  const render::Scene bench = render::benchmark_scene(50, false);
  REQUIRE(both.scene->lighting.directional.size() == 2);
  CHECK(both.scene->lighting.directional[0].to_light == bench.lighting.directional[0].to_light);
  CHECK(both.scene->lighting.directional[1].to_light == glm::vec3(1, 0, 0));
  const auto clear = load_scene(dir.path(), "[scene]\nclear_color = [0, 128, 255]\n");
  CHECK(clear.scene->clear_color == render::Rgba8(0, 128, 255, 255));
}

TEST_CASE("A bad [scene] key is an error naming the file, the line and the key", "[config]") {
  test::ScratchDir dir("scene_bad_keys");
  test::write_text(dir.path() / "t.obj", kTriangleObj);
  const auto [scene, where, problem] = GENERATE(table<std::string, std::string, std::string>({
      {"[scene]\n[[scene.mesh]]\npath = \"t.obj\"\ncolour = [1, 1, 1]\n",
       "exp.toml:6:1: key 'scene.mesh[0].colour'", "unknown key"},
      {"[scene]\n[[scene.mesh]]\nscale = [1, 1, 1]\n", "key 'scene.mesh[0].path'", "missing required key"},
      {"[scene]\nstacks = 50\n", "exp.toml:4:10: key 'scene.stacks'", "applies only with preset"},
      {"[scene]\npreset = \"backdrop\"\ntextured = true\n", "key 'scene.textured'",
       "applies only with preset = \"benchmark\""},
      {"[scene]\npreset = \"sphere\"\n", "key 'scene.preset'",
       "is not one of \"none\", \"benchmark\", \"backdrop\""},
      {"[scene]\nclear_color = [0, 0.5, 1]\n", "key 'scene.clear_color'", "integer 0..255"},
      {"[scene]\nclear_color = [0, 0, 256]\n", "key 'scene.clear_color'", "out of range"},
      {"[scene]\nclear_color = [0, 0, 0]\n[scene.photosphere]\npath = \"s.png\"\n", "key 'scene.clear_color'",
       "does not apply with a [scene.photosphere]"},
      {"[scene.photosphere]\nlayout = \"cube\"\n", "key 'scene.photosphere.path'", "missing required key"},
      {"[scene.photosphere]\npath = \"s.png\"\nlayout = \"sphere\"\n", "key 'scene.photosphere.layout'",
       "is not one of \"equirect\", \"cube\""},
      {"[scene]\n[[scene.light]]\ndirection = [0, 0, 0]\n", "key 'scene.light[0].direction'",
       "must not be zero"},
      {"[scene]\n[[scene.light]]\nposition = [0, 0, 1]\n", "key 'scene.light[0].position'",
       "applies only with kind = \"point\""},
      {"[scene]\n[[scene.light]]\nkind = \"point\"\ndirection = [0, 0, 1]\n",
       "key 'scene.light[0].direction'", "applies only with kind = \"directional\""},
      {"[scene]\n[[scene.light]]\nkind = \"spot\"\n", "key 'scene.light[0].kind'", "is not one of"},
      {"[scene]\n[[scene.mesh]]\npath = \"t.obj\"\nuv_scale = [2, 2]\n", "key 'scene.mesh[0].uv_scale'",
       "applies only with a texture"},
      {"[scene]\n[[scene.mesh]]\npath = \"t.obj\"\nscale = [1, 0, 1]\n", "key 'scene.mesh[0].scale'",
       "out of range"},
      {"[scene]\n[[scene.mesh]]\npath = \"t.obj\"\nrotation_deg = [0, 90]\n",
       "key 'scene.mesh[0].rotation_deg'", "expected 3 numbers"},
      {"[scene]\n[[scene.mesh]]\npath = \"t.obj\"\nalbedo = [1, 1, 2]\n", "key 'scene.mesh[0].albedo'",
       "out of range"},
      {"[scene]\nmesh = \"t.obj\"\n", "key 'scene.mesh'", "expected an array of tables ([[mesh]])"},
  }));
  const std::string msg = error_of(dir.path(), scene);
  INFO(scene);
  CHECK_THAT(msg, Contains(where) && Contains(problem));
}

TEST_CASE("A missing or bad scene file is an error at the key naming it, naming the file", "[config]") {
  test::ScratchDir dir("scene_bad_files");
  test::write_text(dir.path() / "t.obj", kTriangleObj);
  test::write_text(dir.path() / "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
  test::write_text(dir.path() / "points.obj", "v 0 0 0\nv 1 0 0\n");
  test::write_text(dir.path() / "junk.png", "not an image");
  write_image(dir.path() / "wide.png", render::ColorImage(10, 2));
  const std::string p = dir.path().string() + "/";
  const auto [scene, where, problem] = GENERATE_COPY(table<std::string, std::string, std::string>({
      {"[scene]\n[[scene.mesh]]\npath = \"none.obj\"\n", "exp.toml:5:8: key 'scene.mesh[0].path'",
       p + "none.obj:0: cannot open the file"},
      {"[scene]\n[[scene.mesh]]\npath = \"bad.obj\"\n", "key 'scene.mesh[0].path'",
       p + "bad.obj:4: vertex index 4 out of range"},
      {"[scene]\n[[scene.mesh]]\npath = \"points.obj\"\n", "key 'scene.mesh[0].path'",
       p + "points.obj: holds no triangle"},
      {"[scene]\n[[scene.mesh]]\npath = \"t.obj\"\n[[scene.mesh]]\npath = \"t.obj\"\ntexture = "
       "\"none.png\"\n",
       "exp.toml:8:11: key 'scene.mesh[1].texture'", p + "none.png: no such file"},
      {"[scene]\n[[scene.mesh]]\npath = \"t.obj\"\ntexture = \"junk.png\"\n", "key 'scene.mesh[0].texture'",
       p + "junk.png: cannot read"},
      {"[scene.photosphere]\npath = \"none.exr\"\n", "exp.toml:4:8: key 'scene.photosphere.path'",
       p + "none.exr: no such file"},
      {"[scene.photosphere]\npath = \"junk.png\"\n", "key 'scene.photosphere.path'",
       p + "junk.png: cannot read"},
      {"[scene.photosphere]\npath = \"wide.png\"\nlayout = \"cube\"\n", "key 'scene.photosphere.path'",
       p + "wide.png: a cube photosphere's strip is six square faces side by side"},
  }));
  const std::string msg = error_of(dir.path(), scene);
  INFO(scene);
  CHECK_THAT(msg, Contains(where) && Contains(problem));
}

TEST_CASE("Every [scene] key is checked before any of its files is read", "[config]") {
  test::ScratchDir dir("scene_keys_first");
  // The mesh is missing, but the misspelt key later in the file is the error.
  const std::string msg = error_of(dir.path(),
                                   "[scene]\n[[scene.mesh]]\npath = \"none.obj\"\n[[scene.mesh]]\n"
                                   "path = \"none.obj\"\nshine = 3\n");
  CHECK_THAT(msg, Contains("key 'scene.mesh[1].shine': unknown key"));
  CHECK_THAT(msg, !Contains("cannot open"));
  // read_all_tables (what `mtpsim keys` and the key checks use) reads no scene file at all.
  auto doc = config::Document::parse(
      "[scene]\n[[scene.mesh]]\npath = \"none.obj\"\n[scene.photosphere]\npath = "
      "\"none.png\"\n",
      dir.path() / "exp.toml");
  CHECK_NOTHROW(sim::read_all_tables(*doc));
}
