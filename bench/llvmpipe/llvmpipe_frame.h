// llvmpipe_frame.h: the spec scene drawn through Mesa's llvmpipe (OSMesa), the peer that render_bench
// puts beside the project's rasterizer.
//
// Models: scene-spec.md §1–§6 in OpenGL 3.3 compatibility: the mesh uploaded once as interleaved
// 32-byte vertices and 32-bit indices, a vertex shader applying M and the clip matrix (taken from the
// same Scene and Camera the rasterizer draws), a fragment shader with §4's Blinn-Phong shading and §5's
// texture (the project's own mip chain uploaded level by level, LINEAR_MIPMAP_LINEAR, REPEAT), depth
// LESS into a 24-bit buffer, back faces culled. Without MSAA the frame draws into OSMesa's RGBA8
// buffer; with 4× MSAA into a multisampled framebuffer object, resolved by glBlitFramebuffer into it.
// A frame is clear → draw → (resolve) → glFinish. llvmpipe reads LP_NUM_THREADS once, when the first
// context is made, so one process measures one thread count (render_bench re-runs itself per count).
// Ignores: everything of GL the spec does not use.
#pragma once

#include <memory>
#include <string>

#include "render/camera.h"
#include "render/image.h"
#include "render/scene.h"

namespace mtp::bench {

class LlvmpipeFrame {
 public:
  // Makes the context (throws std::runtime_error if OSMesa or a shader fails) and uploads the scene's
  // first object; samples: 1 or 4.
  LlvmpipeFrame(const render::Scene& scene, const render::Camera& camera, int width, int height, int samples);
  ~LlvmpipeFrame();
  LlvmpipeFrame(const LlvmpipeFrame&) = delete;
  LlvmpipeFrame& operator=(const LlvmpipeFrame&) = delete;

  void draw();                       // one timed frame, finished (glFinish)
  render::ColorImage image() const;  // the last frame, row 0 at the bottom
  static std::string renderer();     // GL_RENDERER of a current context ("llvmpipe (LLVM …)")

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace mtp::bench
