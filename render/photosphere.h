// photosphere.h: a panorama of every direction at infinity, drawn behind a frame's geometry.
// Models: the book's photosphere (§7.5) sampled bilinearly along a view direction: an equirectangular
// image (longitude across, wrapping at its seam; latitude down, clamped at the poles) or six cube faces
// +X −X +Y −Y +Z −Z (OpenGL's face orientation, each face top row first as its file stores it, clamped at
// its edges). A pixel whose depth is still the far plane takes it along its centre's direction under the
// camera's rotation; the camera's translation is ignored (at infinity: no parallax).
// Ignores: filtering across cube faces, mipmaps (a panorama is magnified in a headset), HDR, light fields.
// Source: the book's §7.5; OpenGL 4.6 §8.13 table 8.19; docs/models.md, "Photosphere".
#pragma once

#include <array>
#include <filesystem>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "render/camera.h"
#include "render/framebuffer.h"
#include "render/image.h"
#include "sim/core/enum_names.h"

namespace mtp::render {

enum class PhotosphereLayout { equirect, cube };
inline constexpr EnumNames<PhotosphereLayout, 2> kPhotosphereLayoutNames{
    {{PhotosphereLayout::equirect, "equirect"}, {PhotosphereLayout::cube, "cube"}}};

// Equirectangular coordinates of a direction (any length > 0), both in [0, 1]: u across from the left
// edge, u = 1/2 + atan2(x, −z)/(2π) (−Z, the default view, at the centre; +X at 3/4, a turn to the right),
// v down from the top row, v = 1/2 − atan2(y, √(x² + z²))/π (+Y at 0).
glm::dvec2 equirect_uv(const glm::dvec3& direction);
// The unit direction at equirectangular coordinates (u, v): equirect_uv's inverse.
glm::dvec3 equirect_direction(const glm::dvec2& uv);

// A cube face and the coordinates on it, s across from the face's left edge, t down from its top row, both
// in [0, 1]. Faces in the order +X −X +Y −Y +Z −Z (0..5), the major axis the largest |component| (ties:
// x, then y); (s, t) = ((sc/|ma| + 1)/2, (tc/|ma| + 1)/2) with OpenGL's (sc, tc) per face: +X (−z, −y),
// −X (z, −y), +Y (x, z), −Y (x, −z), +Z (x, −y), −Z (−x, −y).
struct CubeUv {
  int face = 0;
  glm::dvec2 st{0.5};
};
CubeUv cube_face_uv(const glm::dvec3& direction);
// The unit direction at (s, t) on a face: cube_face_uv's inverse.
glm::dvec3 cube_direction(const CubeUv& at);

// The most texels along a side of an equirectangular image or a cube face: the 8-bit kernel's float
// coordinate keeps 9 bits below the texel there (24 − 15), more than its 8 bits of weight.
inline constexpr int kMaxPhotosphereSide = 16384;

class Photosphere {
 public:
  // An equirectangular image of 2 × 1 to kMaxPhotosphereSide² texels (any aspect; 2:1 has square texels at
  // the equator). Throws std::invalid_argument for another size.
  static Photosphere equirect(const ColorImage& image);
  // Six square faces of one size (at most kMaxPhotosphereSide), +X −X +Y −Y +Z −Z.
  static Photosphere cube(std::array<ColorImage, 6> faces);
  // A strip of six square faces side by side (width = 6 × height), +X −X +Y −Y +Z −Z from the left.
  static Photosphere cube_strip(const ColorImage& strip);
  // Reads an image file (PNG, EXR or any format OpenImageIO reads, as 8-bit RGB or RGBA) in `layout`
  // (a cube as a strip). Throws std::runtime_error naming the path and the problem.
  static Photosphere load(const std::filesystem::path& path, PhotosphereLayout layout);

  PhotosphereLayout layout() const { return layout_; }
  int images() const { return static_cast<int>(images_.size()); }  // 1 (equirect) or 6 (cube faces)
  // The equirectangular image (i = 0) or face i as given, row 0 at the bottom as every ColorImage.
  ColorImage image(int i) const;

  // The bilinear sample along a direction (any length > 0), in double, rounded to 8 bits: the readable
  // reference (render/bilinear.h's sample_bilinear).
  Rgba8 sample(const glm::dvec3& direction) const;
  // The same with 8-bit weights (render/bilinear.h's fetch_bilinear, within two levels of sample): what a
  // pixel shows, in both renderers. Alpha is the texels'.
  Rgba8 colour(const glm::dvec3& direction) const;

 private:
  Photosphere(PhotosphereLayout layout, std::vector<ColorImage> images);
  // Which stored image a direction reads and where, in its pixel coordinates (y up).
  int locate(const glm::dvec3& direction, double& x, double& y) const;
  PhotosphereLayout layout_;
  // Equirect: the image with one column either side repeating the opposite edge, so that the bilinear
  // fetch's edge clamp wraps in longitude and clamps at the poles. Cube: the six faces.
  std::vector<ColorImage> images_;
};

// The world directions (not of unit length) through the pixel centres of the camera's image drawn at
// width × height pixels (the framebuffer's size, the projection scaled to it): d = R·(tan x, tan y, −1),
// the camera's rotation R only. One expression for both renderers, so they sample the same texels.
class PixelDirections {
 public:
  PixelDirections(const Camera& camera, int width, int height);
  glm::dvec3 at(int x, int y) const { return corner_ + (x + 0.5) * step_x_ + (y + 0.5) * step_y_; }

 private:
  glm::dvec3 corner_, step_x_, step_y_;
};

// Writes the photosphere, along each pixel centre's direction (PixelDirections), into every sample of
// rows [row_begin, row_end) of fb whose depth is still >= 1 (the far plane: nothing was drawn there; depth
// is untouched). Returns the number of pixels with at least one such sample.
std::size_t draw_photosphere(const Photosphere& photosphere, const Camera& camera, Framebuffer& fb,
                             int row_begin, int row_end);

}  // namespace mtp::render
