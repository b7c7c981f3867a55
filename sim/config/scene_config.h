// scene_config.h: [scene], what the rendered world holds, read and checked, then loaded from its files.
// Models: a preset (render/scene.h's benchmark scene or its backdrop), OBJ meshes ([[scene.mesh]]) with a
// transform (translation, rotation about X then Y then Z in degrees, scale) and a material (albedo, its
// ambient, diffuse and specular shares, shininess, a texture), lights ([[scene.light]]), the ambient
// light, a clear colour and a photosphere ([scene.photosphere]); paths relative to the config's folder.
// Every key is checked before `load` reads a file; a bad file is an error at the key naming it.
// Ignores: OBJ materials (.mtl), scene graphs, normal and bump maps (render/shading.h has them; no key yet).
// Source: scene-spec.md §1–§5 (the presets); README.md, "[scene]"; the OBJ format as tinyobjloader reads it.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "render/scene.h"
#include "sim/config/config.h"

namespace mtp::sim {

enum class ScenePreset { none, benchmark, backdrop };
inline constexpr EnumNames<ScenePreset, 3> kScenePresetNames{{{ScenePreset::none, "none"},
                                                              {ScenePreset::benchmark, "benchmark"},
                                                              {ScenePreset::backdrop, "backdrop"}}};

// A [scene] table as read: every key checked, no file read yet.
struct SceneReading {
  std::vector<std::filesystem::path> inputs;  // the files `load` reads, in the order it reads them
  // Reads them and builds the scene; a missing or bad file is a ConfigError at the key that names it
  // (its message naming the file, and for an OBJ the line). Call while the Document lives.
  std::function<std::shared_ptr<const render::Scene>()> load;
};

// nullopt when the document has no [scene] table.
std::optional<SceneReading> read_scene(const config::Table& root);

// One line for `mtpsim check`: "3 objects, 10240 triangles, 2 lights, photosphere equirect 2048 x 1024".
std::string describe_scene(const render::Scene& scene);

}  // namespace mtp::sim
