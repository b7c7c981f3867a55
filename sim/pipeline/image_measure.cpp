#include "sim/pipeline/image_measure.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "render/bilinear.h"
#include "render/framebuffer.h"
#include "render/rotational_warp.h"

namespace mtp::sim {

namespace {

// The rows [y0, y1) of a projection as a projection of their own: the same tangents per pixel, so its
// pixel (x, y) is the full one's (x, y0 + y) (scissoring the ideal image to a band of lines).
Projection rows_window(const Projection& p, int y0, int y1) {
  Fov f = p.fov();
  f.angle_down = std::atan(p.tan_down() + y0 / p.pixels_per_tan_y());
  f.angle_up = std::atan(p.tan_down() + y1 / p.pixels_per_tan_y());
  return Projection(f, p.width(), y1 - y0);
}

// The photometric sums of one pixel: |difference| and its square, over R, G and B.
void add_difference(const render::Rgba8& a, const render::Rgba8& b, double& abs_sum, double& sq_sum) {
  for (int c = 0; c < 3; ++c) {
    const double d = double(a[c]) - double(b[c]);
    abs_sum += std::abs(d);
    sq_sum += d * d;
  }
}

}  // namespace

ImageMeasure::ImageMeasure(const RenderSpec& render, std::shared_ptr<const render::Scene> scene,
                           std::shared_ptr<const metrics::ErrorModel> model, const display::Panel& panel,
                           WarpKind warp, const tracking::MotionSource& truth)
    : render_(render),
      scene_(std::move(scene)),
      model_(std::move(model)),
      panel_(panel),
      warp_(warp),
      truth_(truth) {
  if (!scene_) throw std::invalid_argument("[render] kind = \"raster\" needs a scene ([scene])");
  if (panel.config().order == display::ScanoutOrder::left_to_right)
    throw std::invalid_argument("[render] kind = \"raster\" needs a panel scanned by rows");
  if (warp == WarpKind::nearest_viewpoint)
    throw std::invalid_argument(
        "[render] kind = \"raster\" does not draw [compositor] warp = "
        "\"nearest_viewpoint\"'s viewpoints");
  for (const metrics::EyeGeometry& e : model_->eyes()) {
    if (e.projection.height() != panel.lines())
      throw std::invalid_argument("[render]: an eye's image height differs from the panel's rows");
    if (e.lens) throw std::invalid_argument("[render] kind = \"raster\" does not model the lens yet");
  }
  options_.threads = render.threads;
  if (render.reference == ReferenceKind::ray) ray_ = std::make_unique<const render::RayCaster>(*scene_);
  composed_.resize(model_->eyes().size());
  for (std::size_t e = 0; e < composed_.size(); ++e)
    composed_[e] = render::ColorImage(model_->eyes()[e].projection.width(), panel.lines());
  ideal_ = composed_;
}

render::Camera ImageMeasure::camera(const Pose& head, std::size_t eye) const {
  const metrics::EyeGeometry& g = model_->eyes()[eye];
  return render::eye_camera(head, g.offset, g.projection, render_.near_m, render_.far_m);
}

ImageMeasure::EyeFrame ImageMeasure::draw(const Pose& head, std::size_t eye, int y0, int y1) {
  render::Camera c = camera(head, eye);
  if (y1 >= 0) c.projection = rows_window(c.projection, y0, y1);
  render::Framebuffer fb(c.projection.width(), c.projection.height(), render_.msaa);
  fb.clear(scene_->clear_color);
  render::draw(*scene_, c, fb, options_);
  return EyeFrame{fb.resolve(), fb.depth_image(), c};
}

render::ColorImage ImageMeasure::ideal(const Pose& head, std::size_t eye, int y0, int y1) {
  if (!ray_) return draw(head, eye, y0, y1).colour;
  render::Camera c = camera(head, eye);
  c.projection = rows_window(c.projection, y0, y1);
  return ray_->render(c);
}

void ImageMeasure::frame(const FrameRecord& f) {
  frames_[f.frame_id].pose = f.render_pose;
}

void ImageMeasure::forget_before(const RefreshRecord& rr) {
  std::int64_t oldest = -1;
  for (const ShownBand& b : rr.bands)
    if (b.frame_id >= 0 && (oldest < 0 || b.frame_id < oldest)) oldest = b.frame_id;
  if (oldest > 0) frames_.erase(frames_.begin(), frames_.lower_bound(oldest));
}

const std::vector<ImageMeasure::EyeFrame>& ImageMeasure::drawn(std::int64_t frame_id) {
  Frame& f = frames_.at(frame_id);
  if (f.eyes.empty()) {
    for (std::size_t e = 0; e < model_->eyes().size(); ++e) f.eyes.push_back(draw(f.pose, e));
    ++frames_drawn_;
  }
  return f.eyes;
}

int ImageMeasure::row_of(int line) const {
  return panel_.lines() - 1 - panel_.physical_index(line);  // row 0 is the bottom, physical 0 the top
}

void ImageMeasure::prepare_sources(const RefreshRecord& rr) {
  const std::size_t n_eyes = model_->eyes().size();
  sources_.assign(rr.bands.size(), std::vector<Source>(n_eyes));
  warped_.clear();
  for (std::size_t bi = 0; bi < rr.bands.size(); ++bi) {
    const ShownBand& b = rr.bands[bi];
    if (b.frame_id < 0 || !b.shown.use.tracked) continue;
    const std::vector<EyeFrame>& f = drawn(b.frame_id);
    const Pose& rendered = frames_.at(b.frame_id).pose;
    for (std::size_t e = 0; e < n_eyes; ++e) {
      Source& s = sources_[bi][e];
      if (b.warped && warp_ == WarpKind::positional) {
        // One pose for the band: the positional warp of the frame to it, through depth.
        auto w = std::make_unique<render::PositionalWarpResult>();
        s.camera = camera(b.shown.first, e);
        render::positional_warp(f[e].colour, f[e].depth, f[e].camera, *s.camera, {}, *w);
        s.colour = &w->colour;
        s.warped = w.get();
        warped_.push_back(std::move(w));
      } else {
        s.colour = &f[e].colour;
        s.window_depth = &f[e].depth;
        s.camera = f[e].camera;
        s.rotate = b.warped;
        s.rendered = rendered.orientation;
      }
    }
  }
}

glm::dmat3 ImageMeasure::homography(const Source& s, const ShownBand& b, int line, std::size_t eye) const {
  if (!s.rotate) return glm::dmat3(1.0);
  return render::timewarp_homography(model_->eyes()[eye].projection, s.rendered,
                                     b.shown.at(line, panel_.lines()).orientation);
}

void ImageMeasure::compose(const RefreshRecord& rr, ImageRefresh& out) {
  holes_disocclusion_ = holes_outside_ = 0;
  for (std::size_t bi = 0; bi < rr.bands.size(); ++bi) {
    const ShownBand& b = rr.bands[bi];
    for (std::size_t e = 0; e < composed_.size(); ++e) {
      const Source& s = sources_[bi][e];
      render::ColorImage& img = composed_[e];
      for (int line = b.line_begin; line < b.line_end; ++line) {
        const int y = row_of(line);
        render::Rgba8* row = &img.at(0, y);
        if (!s.colour) {
          std::fill(row, row + img.width, render::Rgba8(0, 0, 0, 255));
          continue;
        }
        if (s.warped) {
          std::memcpy(row, &s.colour->at(0, y), sizeof(render::Rgba8) * img.width);
          for (int x = 0; x < img.width; ++x) {
            const render::HoleKind h = s.warped->hole[static_cast<std::size_t>(y) * img.width + x];
            holes_disocclusion_ += h == render::HoleKind::disocclusion;
            holes_outside_ += h == render::HoleKind::outside;
          }
          continue;
        }
        const glm::dmat3 H = homography(s, b, line, e);
        for (int x = 0; x < img.width; ++x) {
          const glm::dvec3 q = H * glm::dvec3(x + 0.5, y + 0.5, 1.0);
          const glm::dvec2 r(q.x / q.z, q.y / q.z);
          const bool inside =
              q.z > 0 && r.x >= 0 && r.y >= 0 && r.x < s.colour->width && r.y < s.colour->height;
          holes_outside_ += !inside;
          const std::uint32_t t =
              inside ? render::fetch_bilinear(*s.colour, float(r.x), float(r.y), render::Border::black)
                     : render::kBorderBlack;
          std::memcpy(&row[x], &t, sizeof t);
        }
      }
    }
  }
  double total = 0;
  for (const render::ColorImage& img : composed_) total += double(img.width) * img.height;
  out.holes_disocclusion = double(holes_disocclusion_) / total;
  out.holes_outside = double(holes_outside_) / total;
}

ImageMeasure::Surface ImageMeasure::surface(const Source& s, const glm::dmat3& H, const glm::dvec2& p) const {
  Surface f;
  const render::Camera& cam = *s.camera;
  const Projection& proj = cam.projection;
  glm::dvec2 r = p;
  double depth = 0;  // view depth; +inf at infinity
  if (s.warped) {
    const std::size_t i = static_cast<std::size_t>(p.y) * proj.width() + static_cast<std::size_t>(p.x);
    if (s.warped->hole[i] != render::HoleKind::none) return f;
    depth = s.warped->depth[i];
  } else {
    const glm::dvec3 q = H * glm::dvec3(p, 1.0);
    if (!(q.z > 0)) return f;
    r = glm::dvec2(q.x / q.z, q.y / q.z);
    if (!(r.x >= 0 && r.y >= 0 && r.x < proj.width() && r.y < proj.height())) return f;
    const float w =
        s.window_depth->depth[static_cast<std::size_t>(r.y) * proj.width() + static_cast<std::size_t>(r.x)];
    depth = w >= 1.0f ? std::numeric_limits<double>::infinity() : render::view_depth(w, cam.near, cam.far);
  }
  const Vec3 dir = proj.direction(r);  // view space, unit
  f.found = true;
  if (std::isinf(depth)) {
    f.at_infinity = true;
    f.point = glm::dmat3(cam.world_from_eye) * dir;
  } else {
    f.point = Vec3(cam.world_from_eye * glm::dvec4(dir * (depth / -dir.z), 1.0));
  }
  return f;
}

std::size_t ImageMeasure::band_index(const RefreshRecord& rr, int line) const {
  const auto it = std::upper_bound(rr.bands.begin(), rr.bands.end(), line,
                                   [](int l, const ShownBand& b) { return l < b.line_end; });
  return it != rr.bands.end() ? std::size_t(it - rr.bands.begin()) : rr.bands.size() - 1;
}

double ImageMeasure::error_of(const Surface& f, const glm::dmat4& view, std::size_t e,
                              const glm::dvec2& p) const {
  const metrics::EyeGeometry& g = model_->eyes()[e];
  const Vec3 seen = f.at_infinity ? glm::dmat3(view) * f.point : Vec3(view * glm::dvec4(f.point, 1.0));
  if (const std::optional<double> d = metrics::projected_error_px(g, seen, p)) return *d;
  // More than 89° off the true axis: the angle, as the analytic metric's fallback.
  const double c = glm::dot(glm::normalize(seen), g.projection.direction(p));
  return rad_to_deg(std::acos(std::clamp(c, -1.0, 1.0))) * model_->centre_pixels_per_degree();
}

void ImageMeasure::geometric(const RefreshRecord& rr, const std::vector<int>& lines,
                             const std::vector<Pose>& truth,
                             const std::vector<std::vector<std::size_t>>& eyes, ImageRefresh& out) const {
  out.line_error_px.assign(lines.size(), 0.0);
  out.line_pixels.assign(lines.size(), 0);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const int line = lines[i];
    const std::size_t bi = band_index(rr, line);
    const int y = row_of(line);
    double sum = 0, max = 0;
    std::size_t n = 0;
    for (const std::size_t e : eyes[i]) {
      const Source& s = sources_[bi][e];
      if (!s.colour) continue;
      const metrics::EyeGeometry& g = model_->eyes()[e];
      const glm::dmat3 H = homography(s, rr.bands[bi], line, e);
      const render::Camera truth_eye = camera(truth[i], e);
      const glm::dmat4 view = truth_eye.view();
      for (int x = 0; x < g.projection.width(); ++x) {
        const glm::dvec2 p(x + 0.5, y + 0.5);
        const Surface f = surface(s, H, p);
        if (!f.found) continue;
        const double err = error_of(f, view, e, p);
        sum += err;
        max = std::max(max, err);
        ++n;
      }
    }
    out.line_pixels[i] = n;
    out.line_error_px[i] = n ? std::min(sum / double(n), max) : 0.0;
    if (i == 0) out.line0_max_px = max;
  }
}

void ImageMeasure::photometric(const RefreshRecord& rr, ImageRefresh& out) {
  const int lines = panel_.lines();
  const int bands = std::min(render_.reference_bands, lines);
  const display::Panel::RefreshTimes times = panel_.refresh_times(rr.refresh);
  double abs_sum = 0, sq_sum = 0, values = 0;
  for (int k = 0; k < bands; ++k) {
    const int l0 = static_cast<int>(std::int64_t{k} * lines / bands);
    const int l1 = static_cast<int>(std::int64_t{k + 1} * lines / bands);
    const Pose truth = truth_.pose_at(panel_.photon_time(times, (l0 + l1 - 1) / 2)).pose;
    const int ya = std::min(row_of(l0), row_of(l1 - 1)), yb = std::max(row_of(l0), row_of(l1 - 1)) + 1;
    for (std::size_t e = 0; e < composed_.size(); ++e) {
      const render::ColorImage band = ideal(truth, e, ya, yb);
      const render::ColorImage& shown = composed_[e];
      std::copy(band.pixels.begin(), band.pixels.end(), &ideal_[e].at(0, ya));
      for (int y = ya; y < yb; ++y)
        for (int x = 0; x < shown.width; ++x)
          add_difference(shown.at(x, y), band.at(x, y - ya), abs_sum, sq_sum);
      values += 3.0 * shown.width * (yb - ya);
    }
  }
  out.mae = abs_sum / values;
  const double mse = sq_sum / values;
  out.rmse = std::sqrt(mse);
  out.psnr_db =
      mse > 0 ? std::min(kPsnrIdenticalDb, 10.0 * std::log10(255.0 * 255.0 / mse)) : kPsnrIdenticalDb;
}

ImageRefresh ImageMeasure::measure(const RefreshRecord& rr, const std::vector<int>& lines,
                                   const std::vector<Pose>& truth,
                                   const std::vector<std::vector<std::size_t>>& eyes) {
  ImageRefresh out;
  prepare_sources(rr);
  compose(rr, out);
  geometric(rr, lines, truth, eyes, out);
  photometric(rr, out);
  out.frames_drawn = frames_drawn_;
  return out;
}

namespace {

// The heat map's colour of v in [0, 1]: black, red, yellow, white.
render::Rgba8 heat(double v) {
  const double t = std::clamp(v, 0.0, 1.0) * 3.0;
  const auto c = [](double x) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(x, 0.0, 1.0) * 255));
  };
  return render::Rgba8(c(t), c(t - 1.0), c(t - 2.0), 255);
}

// The eyes side by side, left eye left.
render::ColorImage side_by_side(const std::vector<render::ColorImage>& eyes) {
  int width = 0;
  for (const render::ColorImage& e : eyes) width += e.width;
  render::ColorImage out(width, eyes.front().height);
  int x0 = 0;
  for (const render::ColorImage& e : eyes) {
    for (int y = 0; y < e.height; ++y) std::copy(&e.at(0, y), &e.at(0, y) + e.width, &out.at(x0, y));
    x0 += e.width;
  }
  return out;
}

}  // namespace

RefreshImages ImageMeasure::pictures(const RefreshRecord& rr) {
  RefreshImages out;
  out.refresh = rr.refresh;
  out.panel = side_by_side(composed_);
  out.ideal = side_by_side(ideal_);
  const int width = out.panel.width, height = out.panel.height;
  std::vector<double> err(static_cast<std::size_t>(width) * height, -1.0);
  out.depth = {width, height, std::vector<float>(err.size(), 0.0f)};
  const display::Panel::RefreshTimes times = panel_.refresh_times(rr.refresh);
  for (int line = 0; line < panel_.lines(); ++line) {
    const std::size_t bi = band_index(rr, line);
    const int y = row_of(line);
    const Pose truth = truth_.pose_at(panel_.photon_time(times, line)).pose;
    int x0 = 0;
    for (std::size_t e = 0; e < composed_.size(); ++e) {
      const Source& s = sources_[bi][e];
      const int w = composed_[e].width;
      if (s.colour) {
        const glm::dmat3 H = homography(s, rr.bands[bi], line, e);
        const glm::dmat4 view = camera(truth, e).view();
        const glm::dmat4 shown_view = s.camera->view();
        for (int x = 0; x < w; ++x) {
          const glm::dvec2 p(x + 0.5, y + 0.5);
          const Surface f = surface(s, H, p);
          if (!f.found) continue;
          const std::size_t i = static_cast<std::size_t>(y) * width + x0 + x;
          err[i] = error_of(f, view, e, p);
          out.depth.depth[i] = f.at_infinity ? std::numeric_limits<float>::infinity()
                                             : static_cast<float>(-(shown_view * glm::dvec4(f.point, 1.0)).z);
        }
      }
      x0 += w;
    }
  }
  for (double v : err) out.heat_max_px = std::max(out.heat_max_px, v);
  out.heat = render::ColorImage(width, height);
  for (std::size_t i = 0; i < err.size(); ++i)
    out.heat.pixels[i] = err[i] < 0 ? render::Rgba8(0, 0, 64, 255)
                                    : heat(out.heat_max_px > 0 ? err[i] / out.heat_max_px : 0.0);
  return out;
}

}  // namespace mtp::sim
