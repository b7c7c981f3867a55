// OBJ meshes (render/obj_loader.h): a mesh that loads has whole triangles, indices inside its vertex
// array, and finite positions, normals and texture coordinates.
#include <cmath>

#include "fuzz_support.h"
#include "render/obj_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mtp;
  const auto file = fuzz::write_input("mesh.obj", data, size);
  fuzz::guarded([&] {
    const render::Mesh m = render::load_obj(file);
    MTPSIM_FUZZ_CHECK(m.indices.size() % 3 == 0);
    for (const std::uint32_t i : m.indices) MTPSIM_FUZZ_CHECK(i < m.vertices.size());
    for (const render::Vertex& v : m.vertices) {
      for (int k = 0; k < 3; ++k) {
        MTPSIM_FUZZ_CHECK(std::isfinite(v.position[k]));
        MTPSIM_FUZZ_CHECK(std::isfinite(v.normal[k]));
      }
      MTPSIM_FUZZ_CHECK(std::isfinite(v.uv.x) && std::isfinite(v.uv.y));
    }
  });
  return 0;
}
