// obj_loader.h: meshes from Wavefront OBJ files.
//
// Models: the geometry of an OBJ file (v, vn, vt, f with polygons fanned into triangles, negative
// relative indices) read by tinyobjloader into one Mesh; a vertex per distinct (position, normal,
// texcoord) corner. Faces without normals get area-weighted smooth normals per position. Before
// tinyobjloader sees the file, every line is checked, so bad input is a std::runtime_error
// "FILE:LINE: problem" (missing file, malformed face, index 0 or out of range, NaN or infinite
// numbers) and never a crash or a silently repaired mesh. Ignores: materials (.mtl), groups, lines,
// points, curves, free-form surfaces (the loader skips them).
#pragma once

#include <filesystem>

#include "render/mesh.h"

namespace mtp::render {

Mesh load_obj(const std::filesystem::path& path);

}  // namespace mtp::render
