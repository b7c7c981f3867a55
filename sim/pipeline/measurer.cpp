#include "sim/pipeline/measurer.h"

#include <algorithm>
#include <cstdint>
#include <span>

namespace mtp::sim {

LinePoints points_of(const display::Panel& panel, const MetricSpec& m, int line) {
  LinePoints lp;
  lp.line = line;
  const metrics::ErrorModel& model = *m.model;
  const int physical = panel.physical_index(line);
  const display::Eye eye = panel.eye_of_line(line);
  const bool columns_scanned = panel.config().order == display::ScanoutOrder::left_to_right;
  std::vector<std::size_t> eyes;
  if (eye == display::Eye::right && model.eyes().size() > 1)
    eyes = {1};
  else if (eye == display::Eye::both && m.both_eyes && model.eyes().size() > 1)
    eyes = {0, 1};
  else
    eyes = {0};
  for (std::size_t e : eyes) {
    const Projection& proj = model.eyes()[e].projection;
    for (int c = 0; c < m.columns; ++c) {
      const double along = (2.0 * c + 1.0) / (2.0 * m.columns);
      glm::dvec2 px;
      if (columns_scanned) {
        const int x = physical % proj.width();
        px = {x + 0.5, along * proj.height()};
      } else {
        px = {along * proj.width(), proj.height() - physical - 0.5};  // row 0 is the top, y counts up
      }
      lp.points.push_back({e, px, model.view_direction(e, px)});
    }
  }
  return lp;
}

Measurer::Measurer(const ExperimentSpec& spec, const display::Panel& panel, ExperimentOutput& out,
                   ExperimentResult& r)
    : spec_(spec),
      panel_(panel),
      truth_(*spec.motion.truth),
      out_(out),
      r_(r),
      measure_from_(TimePoint::origin() + spec.warmup),
      ref_(points_of(panel, spec.metric, panel.lines() / 2)) {
  const int n_lines = panel.lines();
  const int want = spec.metric.lines;
  if (want == 0 || want >= n_lines) {
    for (int l = 0; l < n_lines; ++l) lines_.push_back(points_of(panel, spec.metric, l));
  } else {
    for (int i = 0; i < want; ++i)
      lines_.push_back(
          points_of(panel, spec.metric,
                    static_cast<int>((2 * std::int64_t{i} + 1) * n_lines / (2 * std::int64_t{want}))));
  }
  line_err_ = StreamingStatsBlock(lines_.size(), pixel_stats());
  line_lat_ = StreamingStatsBlock(lines_.size(), ms_stats());
  line_band_.assign(lines_.size(), nullptr);
  line_shown_.assign(lines_.size(), Pose{});
  batched_ = metrics::ErrorBatch::applies(*spec.metric.model);
  item_begin_.push_back(0);
  for (const LinePoints& l : lines_) {
    if (batched_)
      for (const LinePoint& q : l.points) batch_.add_point(*spec.metric.model, q.eye, q.pixel, q.direction);
    item_begin_.push_back(item_begin_.back() + l.points.size());
    max_points_ = std::max(max_points_, l.points.size());
    points_per_line_ = std::min(points_per_line_, l.points.size());
  }
  if (spec.render.drawn()) {
    image_ = std::make_unique<ImageMeasure>(spec.render, spec.scene, spec.metric.model, panel,
                                            spec.stages.warp, truth_);
    const auto eyes_of = [](const LinePoints& l) {
      std::vector<std::size_t> eyes;
      for (const LinePoint& q : l.points)
        if (std::find(eyes.begin(), eyes.end(), q.eye) == eyes.end()) eyes.push_back(q.eye);
      return eyes;
    };
    image_lines_.push_back(ref_.line);
    image_eyes_.push_back(eyes_of(ref_));
    for (const LinePoints& l : lines_) {
      image_lines_.push_back(l.line);
      image_eyes_.push_back(eyes_of(l));
    }
    image_line_err_ = StreamingStatsBlock(lines_.size(), pixel_stats());
    r.image = true;
  }
}

void Measurer::frame(const FrameRecord& f) {
  if (image_) image_->frame(f);
}

void Measurer::measure_image(const RefreshRecord& rr, DisplayedFrame& d) {
  const ImageRefresh m = image_->measure(rr, image_lines_, truth_at_, image_eyes_);
  ImageFrameErrors e;
  e.error_px = m.line_error_px[0];
  e.error_px_max = m.line0_max_px;
  e.mae = m.mae, e.rmse = m.rmse, e.psnr_db = m.psnr_db;
  e.holes_disocclusion = m.holes_disocclusion, e.holes_outside = m.holes_outside;
  std::size_t k = 0;
  for (double v :
       {e.error_px, e.error_px_max, e.mae, e.rmse, e.psnr_db, e.holes_disocclusion, e.holes_outside})
    image_frame_.put(k++, v);
  image_frame_.add_round();
  for (std::size_t i = 0; i < lines_.size(); ++i)
    if (m.line_pixels[i + 1] > 0) image_line_err_.put(i, m.line_error_px[i + 1]);
  image_line_err_.add_round();
  d.image = e;
  const auto& asked = spec_.image_refreshes;
  if ((spec_.images_every > 0 && rr.refresh % spec_.images_every == 0) ||
      std::find(asked.begin(), asked.end(), rr.refresh) != asked.end()) {
    const RefreshImages pictures = image_->pictures(rr);
    r_.pictures.emplace_back(rr.refresh, pictures.heat_max_px);
    out_.images(pictures);
  }
  r_.frames_drawn = m.frames_drawn;
  r_.frames_kept_max = std::max(r_.frames_kept_max, image_->frames_kept());
}

template <class Has, class Value>
void Measurer::put_lines(StreamingStatsBlock& block, bool every, Has has, Value value) {
  if (every) {
    const std::span<double> row = block.put_all();
    for (std::size_t i = 0; i < row.size(); ++i) row[i] = value(i);
  } else {
    for (std::size_t i = 0; i < block.size(); ++i)
      if (has(i)) block.put(i, value(i));
  }
  block.add_round();
}

void Measurer::refresh(const RefreshRecord& rr) {
  if (image_) image_->forget_before(rr);
  if (rr.vblank < measure_from_) return;
  if (spec_.bands_csv)
    for (const ShownBand& b : rr.bands) out_.band(BandRow{b, rr.refresh});
  const ShownBand& ref = band_of(rr, ref_.line);
  if (ref.frame_id < 0 || !ref.shown.use.tracked) return;
  const metrics::ErrorModel& model = *spec_.metric.model;
  const int lines = panel_.lines();
  const display::Panel::RefreshTimes times = panel_.refresh_times(rr.refresh);
  // The photon times of the reference line and the measured lines, and the truth at all of them in
  // one call (a source may answer a batch of close times for less than one at a time).
  const std::vector<Duration>& offsets = photon_offsets(times);
  for (std::size_t k = 0; k < offsets.size(); ++k) photon_[k] = times.scanout_start + offsets[k];
  truth_.poses_at(photon_, truth_at_);
  DisplayedFrame d;
  d.refresh = rr.refresh;
  d.frame_id = ref.frame_id;
  d.repeat = rr.repeat;
  d.vblank = rr.vblank;
  d.pose_time = ref.pose_time;
  d.photon_time = photon_[0];
  d.bands = static_cast<int>(rr.bands.size());
  d.tear_lines = static_cast<int>(rr.tear_lines.size());
  d.warped = ref.warped;
  d.stale = ref.stale;
  d.predicted_display = ref.predicted_display;
  const PoseUse& u = ref.shown.use;
  d.sensor_time = u.sensor;
  d.latency_ms = (d.photon_time - u.sensor).millis();
  const TimePoint written = panel_.line_write_time(times, ref_.line);
  const TimePoint app_end = std::max(u.done, u.read);
  d.tracking_ms = (u.arrival - u.sensor).millis();
  d.staleness_ms = (u.read - u.arrival).millis();
  d.app_ms = (app_end - u.read).millis();
  d.wait_ms = (written - app_end).millis();
  d.display_ms = (d.photon_time - written).millis();
  d.horizon_ms = u.horizon.millis();
  d.imu_to_display_ms = (rr.vblank - u.sensor).millis();
  d.predict_to_display_ms = (rr.vblank - u.read).millis();
  d.render_to_display_ms = (rr.vblank - ref.submitted).millis();
  if (d.render_to_display_ms > kReusedAfterMs) ++r_.reused;
  const Pose& true_pose = truth_at_[0];
  const Pose shown = ref.shown.at(ref_.line, lines);
  d.error_deg = rad_to_deg(angle_between(shown.orientation, true_pose.orientation));
  d.error_angle_px = model.angle_px(d.error_deg);
  double sum = 0;
  for (const LinePoint& q : ref_.points) {
    const double e = model.error_px(shown, true_pose, q.eye, q.pixel, q.direction);
    sum += e;
    d.error_px_max = std::max(d.error_px_max, e);
  }
  // Never above the maximum by rounding; one point (or an eye's two equal ones): the maximum, bit for bit.
  d.error_px = std::min(sum / static_cast<double>(ref_.points.size()), d.error_px_max);
  {
    std::size_t k = 0;
    for (double v : {d.error_px, d.error_px_max, d.error_angle_px, d.latency_ms, d.tracking_ms,
                     d.staleness_ms, d.app_ms, d.wait_ms, d.display_ms, d.horizon_ms, d.imu_to_display_ms,
                     d.predict_to_display_ms, d.render_to_display_ms})
      frame_.put(k++, v);
    frame_.add_round();
  }
  ++r_.measured;
  if (image_) measure_image(rr, d);
  out_.frame(d);
  measure_lines(rr);
}

void Measurer::measure_lines(const RefreshRecord& rr) {
  const metrics::ErrorModel& model = *spec_.metric.model;
  const ShownBand& front = rr.bands.front();
  const bool one_pose = rr.bands.size() == 1 && !front.shown.per_line;
  if (!one_pose)
    for (std::size_t i = 0; i < lines_.size(); ++i) {
      const ShownBand& b = rr.bands.size() == 1 ? front : band_of(rr, lines_[i].line);
      line_band_[i] = b.frame_id >= 0 && b.shown.use.tracked ? &b : nullptr;
      if (line_band_[i]) line_shown_[i] = b.shown.at(lines_[i].line, panel_.lines());
    }
  const auto band = [&](std::size_t i) { return one_pose ? &front : line_band_[i]; };
  const auto shown = [&](std::size_t i) -> const Pose& {
    return one_pose ? front.shown.first : line_shown_[i];
  };
  if (batched_) {
    batch_.shown_uniform = one_pose;
    batch_.shown = front.shown.first.orientation;
    for (std::size_t i = 0; i < lines_.size(); ++i) {
      if (!band(i)) continue;  // its points are computed and ignored
      for (std::size_t k = item_begin_[i]; k < item_begin_[i + 1]; ++k) {
        if (!one_pose) batch_.set_shown(k, line_shown_[i].orientation);
        batch_.set_truth(k, truth_at_[i + 1].orientation);
      }
    }
    metrics::errors_px(batch_);
  }
  // Point j of line i: the batch's answer, or error_px where the batch has none.
  const auto error_of = [&](std::size_t i, std::size_t j) {
    const std::size_t k = item_begin_[i] + j;
    if (batched_ && batch_.ok[k]) return batch_.err[k];
    const LinePoint& q = lines_[i].points[j];
    return model.error_px(shown(i), truth_at_[i + 1], q.eye, q.pixel, q.direction);
  };
  // One round per column (and eye): each line's j-th point.
  for (std::size_t j = 0; j < max_points_; ++j)
    put_lines(
        line_err_, one_pose && j < points_per_line_,
        [&](std::size_t i) { return band(i) && j < lines_[i].points.size(); },
        [&](std::size_t i) { return error_of(i, j); });
  put_lines(
      line_lat_, one_pose, [&](std::size_t i) { return band(i) != nullptr; },
      [&](std::size_t i) { return (photon_[i + 1] - band(i)->shown.use.sensor).millis(); });
}

void Measurer::finish() {
  Distribution* frame_stats[] = {&r_.error_px,
                                 &r_.error_px_max,
                                 &r_.error_angle_px,
                                 &r_.latency_ms,
                                 &r_.tracking_ms,
                                 &r_.staleness_ms,
                                 &r_.app_ms,
                                 &r_.wait_ms,
                                 &r_.display_ms,
                                 &r_.horizon_ms,
                                 &r_.imu_to_display_ms,
                                 &r_.predict_to_display_ms,
                                 &r_.render_to_display_ms};
  for (std::size_t k = 0; k < std::size(frame_stats); ++k) *frame_stats[k] = frame_.stats(k).summary();
  for (std::size_t i = 0; i < lines_.size(); ++i) {
    const int l = lines_[i].line;
    r_.lines.push_back({l,
                        panel_.physical_index(l),
                        display::to_string(panel_.eye_of_line(l)),
                        line_err_.stats(i).summary(),
                        line_lat_.stats(i).summary(),
                        {}});
    if (image_) r_.lines.back().image_error_px = image_line_err_.stats(i).summary();
  }
  if (image_) {
    Distribution* image_stats[] = {&r_.image_error_px, &r_.image_error_px_max, &r_.image_mae,
                                   &r_.image_rmse,     &r_.image_psnr_db,      &r_.holes_disocclusion,
                                   &r_.holes_outside};
    for (std::size_t k = 0; k < std::size(image_stats); ++k)
      *image_stats[k] = image_frame_.stats(k).summary();
  }
}

const ShownBand& Measurer::band_of(const RefreshRecord& rr, int line) {
  const auto it = std::upper_bound(rr.bands.begin(), rr.bands.end(), line,
                                   [](int l, const ShownBand& b) { return l < b.line_end; });
  return it != rr.bands.end() ? *it : rr.bands.back();
}

const std::vector<Duration>& Measurer::photon_offsets(const display::Panel::RefreshTimes& t) {
  const Duration period = t.next_scanout_start - t.scanout_start;
  for (const Timing& k : timings_)
    if (k.active == t.active && k.next_active == t.next_active && k.period == period) return k.offsets;
  if (timings_.size() < kTimingsKept) timings_.emplace_back();
  Timing& k = timings_[next_timing_];
  next_timing_ = (next_timing_ + 1) % kTimingsKept;
  k.active = t.active, k.next_active = t.next_active, k.period = period;
  k.offsets.clear();
  k.offsets.push_back(panel_.photon_time(t, ref_.line) - t.scanout_start);
  for (const LinePoints& l : lines_) k.offsets.push_back(panel_.photon_time(t, l.line) - t.scanout_start);
  photon_.resize(k.offsets.size());
  truth_at_.resize(k.offsets.size());
  return k.offsets;
}

StreamingStats Measurer::pixel_stats() {
  return StreamingStats(StreamingStats::kDefaultRelativeError, kPixelResolution);
}

StreamingStats Measurer::share_stats() {
  return StreamingStats(StreamingStats::kDefaultRelativeError, 1e-9);
}

StreamingStats Measurer::ms_stats() {
  return StreamingStats(StreamingStats::kDefaultRelativeError, kMsResolution);
}

}  // namespace mtp::sim
