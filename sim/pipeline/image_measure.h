// image_measure.h: the error measured in the pixels shown, refresh by refresh ([render] kind = "raster").
// Models: each application frame drawn per eye at its render pose (render/rasterizer.h) through the
// metric's eye projections and offsets, when a measured refresh first shows it; each panel line taken from
// the band (bands.csv) that shows it, warped as the compositor warped it (a rotation, H = K·R·K⁻¹ per line,
// render/rotational_warp.h; positional: render/positional_warp.h through depth, with its holes); per
// shown pixel the geometric error (its surface point, from the source image's depth and camera, projected
// by the true eye at the line's photon time, against the pixel); per reference band the photometric error
// against the ideal image (the scene at the true pose at the band's middle photon time, scissored; drawn
// by the rasterizer or, [render] reference = "ray", the ray caster, render/ray_caster.h).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "display/panel.h"
#include "render/camera.h"
#include "render/image.h"
#include "render/positional_warp.h"
#include "render/rasterizer.h"
#include "render/ray_caster.h"
#include "render/scene.h"
#include "sim/core/pose.h"
#include "sim/metrics/mtp_error.h"
#include "sim/pipeline/experiment.h"
#include "sim/pipeline/render_registry.h"
#include "sim/pipeline/vwg_loop.h"
#include "tracking/motion_source.h"

namespace mtp::sim {

// One measured refresh in the pixels shown.
struct ImageRefresh {
  // Per asked line: the mean geometric error over its shown pixels in the eyes measured (px), and how
  // many pixels had a surface point (0: none, the mean is not defined).
  std::vector<double> line_error_px;
  std::vector<std::size_t> line_pixels;
  double line0_max_px = 0;  // the largest on the first asked line (the reference line)
  // Over the panel (both eyes, every line) against the reference bands' ideal images: mean absolute
  // difference and RMS over R, G, B (0..255), PSNR (dB, 100 for identical images).
  double mae = 0, rmse = 0, psnr_db = 0;
  // Shares of the panel's pixels with no surface point: a positional warp's disocclusions, and pixels
  // whose source lies outside the rendered image (or behind its eye).
  double holes_disocclusion = 0, holes_outside = 0;
  std::uint64_t frames_drawn = 0;  // frames drawn so far in the run (both eyes each)
};

// A PSNR for identical images.
inline constexpr double kPsnrIdenticalDb = 100.0;

class ImageMeasure {
 public:
  // scene and model must outlive it. Throws std::invalid_argument for a sideways panel (columns scanned).
  ImageMeasure(const RenderSpec& render, std::shared_ptr<const render::Scene> scene,
               std::shared_ptr<const metrics::ErrorModel> model, const display::Panel& panel, WarpKind warp,
               const tracking::MotionSource& truth);

  // Every frame as it starts: its render pose is kept until no refresh can show it.
  void frame(const FrameRecord& f);
  // Forgets the frames no later refresh can show (older than every frame this refresh shows).
  void forget_before(const RefreshRecord& rr);
  // Measures one refresh: `lines` the asked lines (scanout order), `truth` the true pose at each one's
  // photon time, `eyes` per asked line the eyes measured (as the analytic metric's points).
  ImageRefresh measure(const RefreshRecord& rr, const std::vector<int>& lines, const std::vector<Pose>& truth,
                       const std::vector<std::vector<std::size_t>>& eyes);
  // The panel as composed by the last measure(), per eye (row 0 at the bottom).
  const std::vector<render::ColorImage>& panel_images() const { return composed_; }
  std::size_t frames_kept() const { return frames_.size(); }
  // The last measured refresh's pictures (after measure()): every line's geometric error for the heat
  // map, against the true pose at each line's photon time.
  RefreshImages pictures(const RefreshRecord& rr);

 private:
  struct EyeFrame {
    render::ColorImage colour;
    render::DepthImage depth;
    render::Camera camera;
  };
  struct Frame {
    Pose pose;
    std::vector<EyeFrame> eyes;  // empty until drawn
  };
  // What one band shows in one eye: the image its pixels come from, and how a display pixel finds its
  // source pixel (a rotation homography per line, or none).
  struct Source {
    const render::ColorImage* colour = nullptr;            // null: nothing shown (black), no surface
    const render::DepthImage* window_depth = nullptr;      // the frame's depth (rotational or no warp)
    const render::PositionalWarpResult* warped = nullptr;  // a positional warp's result instead
    std::optional<render::Camera> camera;  // the camera the source image was drawn (or warped) for
    bool rotate = false;                   // warped by rotation: per line H = K·R·K⁻¹
    Quat rendered;                         // the source's orientation (rotate)
  };
  struct Surface {
    bool found = false, at_infinity = false;
    Vec3 point;  // world: the point, or the direction at infinity
  };
  EyeFrame draw(const Pose& head, std::size_t eye, int y0 = 0, int y1 = -1);
  // The ideal image of eye `eye` at the true pose `head`, rows [y0, y1), by the reference's renderer.
  render::ColorImage ideal(const Pose& head, std::size_t eye, int y0, int y1);
  const std::vector<EyeFrame>& drawn(std::int64_t frame_id);
  render::Camera camera(const Pose& head, std::size_t eye) const;
  void prepare_sources(const RefreshRecord& rr);
  glm::dmat3 homography(const Source& s, const ShownBand& b, int line, std::size_t eye) const;
  void compose(const RefreshRecord& rr, ImageRefresh& out);
  Surface surface(const Source& s, const glm::dmat3& H, const glm::dvec2& p) const;
  // The geometric error of eye e's pixel p showing surface f, seen by the true eye `view`.
  double error_of(const Surface& f, const glm::dmat4& view, std::size_t e, const glm::dvec2& p) const;
  std::size_t band_index(const RefreshRecord& rr, int line) const;
  void geometric(const RefreshRecord& rr, const std::vector<int>& lines, const std::vector<Pose>& truth,
                 const std::vector<std::vector<std::size_t>>& eyes, ImageRefresh& out) const;
  void photometric(const RefreshRecord& rr, ImageRefresh& out);
  int row_of(int line) const;

  RenderSpec render_;
  std::shared_ptr<const render::Scene> scene_;
  std::shared_ptr<const metrics::ErrorModel> model_;
  const display::Panel& panel_;
  WarpKind warp_;
  render::RasterOptions options_;
  const tracking::MotionSource& truth_;
  std::unique_ptr<const render::RayCaster> ray_;  // the ray reference's caster (its BVH built once), or null
  std::map<std::int64_t, Frame> frames_;
  std::uint64_t frames_drawn_ = 0;
  // This refresh: per band, per eye, its source (and a positional warp's results); the composed panel.
  std::vector<std::vector<Source>> sources_;
  std::vector<std::unique_ptr<render::PositionalWarpResult>> warped_;
  std::vector<render::ColorImage> composed_, ideal_;
  std::size_t holes_disocclusion_ = 0, holes_outside_ = 0;
};

}  // namespace mtp::sim
