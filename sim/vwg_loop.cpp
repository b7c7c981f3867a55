#include "sim/vwg_loop.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <stdexcept>

#include "display/front_buffer.h"
#include "sim/core/event_queue.h"
#include "sim/phases.h"

namespace mtp::sim {

namespace {

using display::FrameTiming;
using display::Panel;
using display::Presenter;

// The application side shared by the direct and compositor arrangements: pacing, pose sample, render.
struct App {
  const Panel& panel;
  const LoopConfig& cfg;
  const tracking::MotionSource& tracker;
  EventQueue& q;
  LoopResult& out;
  display::FramePacer pacer;
  std::optional<FrameTiming> timing;  // the pacer's answer for the frame about to start

  App(const Panel& p, const LoopConfig& c, const tracking::MotionSource& t, EventQueue& queue, LoopResult& o,
      display::PacerConfig pc)
      : panel(p), cfg(c), tracker(t), q(queue), out(o), pacer(p, pc) {}

  // Asks the pacer (if any) when to start the next frame; returns false when the frame would start too
  // late (at or after the end), else schedules `begin` then or returns true to begin now.
  template <class Begin>
  bool pace(Begin begin) {
    if (q.now() >= cfg.end) return false;
    if (cfg.pacer.enabled && !timing) {
      timing = pacer.wait_frame(q.now());
      if (timing->wake > q.now()) {
        if (timing->wake < cfg.end) q.schedule(timing->wake, phase::app, begin);
        return false;
      }
    }
    return true;
  }

  FrameRecord& start_frame() {
    FrameRecord f;
    f.frame_id = static_cast<std::int64_t>(out.frames.size());
    f.start = q.now();
    f.pose_sample = q.now();
    f.render_pose = tracker.pose_at(f.pose_sample).pose;
    f.render_done = f.start + cfg.render_time;
    if (timing) {
      f.target_refresh = timing->target_refresh;
      f.predicted_display = timing->predicted_display;
      timing.reset();
    }
    out.frames.push_back(f);
    return out.frames.back();
  }
};

// Direct: app -> presenter -> panel.
struct Direct {
  const LoopConfig& cfg;
  EventQueue q;
  LoopResult out;
  Presenter pres;
  App app;

  Direct(const Panel& p, const LoopConfig& c, const tracking::MotionSource& t)
      : cfg(c), q(p.vblank_start(0)), pres(p, {c.present_mode, c.image_count}), app(p, c, t, q, out, [&] {
          display::PacerConfig pc = c.pacer;
          pc.deadline_before_vblank = Duration::zero();
          pc.compositor = false;
          return pc;
        }()) {}

  void next_frame() {
    if (app.pace([this] { begin(); })) begin();
  }
  void begin() {
    if (q.now() >= cfg.end) return;
    const std::optional<int> image = pres.acquire(q.now());
    if (!image) {  // blocked: the next vblank may free one
      const TimePoint next = app.panel.vblank_start(app.panel.clock().index_after(q.now()));
      if (next < cfg.end) q.schedule(next, phase::app, [this] { begin(); });
      return;
    }
    const FrameRecord& f = app.start_frame();
    q.schedule(f.render_done, phase::app, [this, img = *image, id = f.frame_id] {
      pres.present(q.now(), img, id);
      app.pacer.report_render(cfg.render_time);
      next_frame();
    });
  }
};

// Compositor: app -> (newest finished frame) -> late warp -> presenter -> panel.
struct Composited {
  struct Warp {
    std::int64_t app_frame;
    Pose pose;  // warp orientation, the frame's render position
    TimePoint time;
  };
  const Panel& panel;
  const LoopConfig& cfg;
  EventQueue q;
  LoopResult out;
  Presenter pres;
  App app;
  std::int64_t newest_done = -1;
  std::vector<Warp> warps;

  Composited(const Panel& p, const LoopConfig& c, const tracking::MotionSource& t)
      : panel(p),
        cfg(c),
        q(p.vblank_start(0)),
        pres(p, {c.present_mode, c.image_count}),
        app(p, c, t, q, out, [&] {
          display::PacerConfig pc = c.pacer;
          pc.deadline_before_vblank = c.compositor.margin;
          pc.compositor = true;
          return pc;
        }()) {}

  void next_frame() {
    if (app.pace([this] { begin(); })) begin();
  }
  void begin() {
    if (q.now() >= cfg.end) return;
    const FrameRecord& f = app.start_frame();
    q.schedule(f.render_done, phase::app, [this, id = f.frame_id] {
      newest_done = id;
      app.pacer.report_render(cfg.render_time);
      next_frame();
    });
  }
  void warp(std::int64_t n) {
    const TimePoint next = display::warp_start(panel, cfg.compositor, n + 1);
    if (next < cfg.end) q.schedule(next, phase::compositor, [this, n] { warp(n + 1); });
    if (newest_done < 0) return;
    const FrameRecord& f = out.frames[static_cast<std::size_t>(newest_done)];
    const Pose now_pose = app.tracker.pose_at(q.now()).pose;
    const std::int64_t id = static_cast<std::int64_t>(warps.size());
    warps.push_back({newest_done, Pose{now_pose.orientation, f.render_pose.position}, q.now()});
    const TimePoint done = q.now() + cfg.compositor.warp_time;
    q.schedule(done, phase::compositor, [this, id, n] {
      const std::optional<int> image = pres.acquire(q.now());
      if (!image) {  // every compositor image is queued or on screen: this warp is lost
        ++out.presentation.lost_warps;
        return;
      }
      pres.present(q.now(), *image, id);
      app.pacer.report_compositor(cfg.compositor.warp_time);
      ++out.presentation.warps;
      if (q.now() >= panel.vblank_start(n)) ++out.presentation.late_warps;
    });
  }
};

std::vector<RefreshRecord> records_from(const Presenter& pres, TimePoint end,
                                        const std::function<ShownBand(const display::ScreenBand&)>& band) {
  std::vector<RefreshRecord> out;
  for (const display::ScreenRefresh& r : pres.refreshes()) {
    const TimePoint vblank = pres.panel().vblank_start(r.refresh);
    if (vblank >= end) break;
    RefreshRecord rr;
    rr.refresh = r.refresh;
    rr.vblank = vblank;
    for (const display::ScreenBand& b : r.bands) rr.bands.push_back(band(b));
    rr.tear_lines = r.tear_lines;
    out.push_back(std::move(rr));
  }
  return out;
}

void run_beam_racing(const Panel& panel, const LoopConfig& cfg, const tracking::MotionSource& tracker,
                     LoopResult& out) {
  const int slices = cfg.beam.slices;
  const std::vector<Duration> times(static_cast<std::size_t>(slices), cfg.render_time / slices);
  display::FrontBuffer buffer(panel, slices);
  TimePoint gpu_free = TimePoint::min();
  for (std::int64_t n = 0; panel.vblank_start(n) < cfg.end; ++n) {
    // No runs: the GPU was still busy with earlier refreshes when this one's scanout ended (dropped).
    const std::vector<display::SliceRun> runs = display::race_refresh(panel, n, cfg.beam, times, gpu_free);
    RefreshRecord rr;
    rr.refresh = n;
    rr.vblank = panel.vblank_start(n);
    rr.dropped = runs.empty();
    for (const display::SliceRun& s : runs) {
      FrameRecord f;
      f.frame_id = static_cast<std::int64_t>(out.frames.size());
      f.start = f.pose_sample = s.start;
      f.render_done = s.done;
      f.render_pose = tracker.pose_at(s.start).pose;
      f.target_refresh = n;
      f.slice = s.slice;
      out.frames.push_back(f);
      buffer.write(s.slice, f.frame_id, s.done);
      gpu_free = s.done;
    }
    // Each line shows the newest slice write done before the beam read it; lines showing anything but
    // this refresh's own slice (an earlier refresh's, or nothing yet) are stale.
    for (const display::ScreenBand& b : buffer.scan(n)) {
      ShownBand band{b.line_begin, b.line_end, b.frame_id, Pose{}, TimePoint{}, false, true};
      if (b.frame_id >= 0) {
        const FrameRecord& f = out.frames[static_cast<std::size_t>(b.frame_id)];
        band.pose = f.render_pose;
        band.pose_time = f.pose_sample;
        band.stale = f.target_refresh != n;
      }
      if (band.stale) out.presentation.stale_lines += band.line_end - band.line_begin;
      rr.bands.push_back(band);
    }
    buffer.forget_before(panel.scanout_start(n + 1));
    rr.late_slices = display::late_slices(runs);
    out.presentation.slices += static_cast<std::int64_t>(runs.size());
    out.presentation.late_slices += rr.late_slices;
    if (rr.dropped) out.presentation.dropped_slices += slices;
    // What ran, in the events an event-driven run would have had: this refresh's scanout and each
    // slice rendered (see LoopResult::events).
    out.events += 1 + static_cast<std::uint64_t>(runs.size());
    out.refreshes.push_back(std::move(rr));
  }
}

// Frame counts, repeats, presentation statistics and prediction errors, from the records.
void finish(const Panel& panel, const LoopConfig& cfg, LoopResult& out) {
  const RefreshRecord* prev = nullptr;
  for (RefreshRecord& r : out.refreshes) {
    std::int64_t last = -2;
    bool all_previous = prev != nullptr && prev->bands.back().frame_id >= 0;
    for (const ShownBand& b : r.bands) {
      if (prev && b.frame_id != prev->bands.back().frame_id) all_previous = false;
      if (b.frame_id < 0 || b.frame_id == last) continue;
      last = b.frame_id;
      FrameRecord& f = out.frames[static_cast<std::size_t>(b.frame_id)];
      if (f.times_shown++ == 0) f.first_refresh = r.refresh;
    }
    r.repeat = all_previous;
    prev = &r;
  }
  std::vector<display::ScreenRefresh> screen;
  screen.reserve(out.refreshes.size());
  for (const RefreshRecord& r : out.refreshes) {
    display::ScreenRefresh s;
    s.refresh = r.refresh;
    s.tear_lines = r.tear_lines;
    for (const ShownBand& b : r.bands) s.bands.push_back({b.line_begin, b.line_end, b.frame_id});
    screen.push_back(std::move(s));
  }
  std::vector<std::int64_t> ids;
  ids.reserve(out.frames.size());
  for (const FrameRecord& f : out.frames) ids.push_back(f.frame_id);
  out.presentation.stats = display::presentation_stats(screen, ids);

  if (!cfg.pacer.enabled || cfg.beam_racing) return;
  // The prediction is for the middle line: compare with the first refresh whose middle line shows the frame
  // (with vsync off the frame's lower lines may appear a refresh earlier).
  const int mid = panel.lines() / 2;
  std::vector<std::int64_t> mid_first(out.frames.size(), -1);
  for (const RefreshRecord& r : out.refreshes)
    for (const ShownBand& b : r.bands)
      if (b.line_begin <= mid && mid < b.line_end && b.frame_id >= 0 &&
          mid_first[static_cast<std::size_t>(b.frame_id)] < 0)
        mid_first[static_cast<std::size_t>(b.frame_id)] = r.refresh;
  double sum = 0;
  for (const FrameRecord& f : out.frames) {
    const std::int64_t shown = mid_first[static_cast<std::size_t>(f.frame_id)];
    if (f.target_refresh < 0 || shown < 0) continue;
    const double e = (panel.photon_time(shown, mid) - f.predicted_display).millis();
    sum += e;
    out.presentation.prediction_error_ms_max_abs =
        std::max(out.presentation.prediction_error_ms_max_abs, std::abs(e));
    ++out.presentation.paced_frames_shown;
  }
  if (out.presentation.paced_frames_shown > 0)
    out.presentation.prediction_error_ms_mean =
        sum / static_cast<double>(out.presentation.paced_frames_shown);
}

}  // namespace

namespace {
// Runs q to config.end, in a hundred steps of simulated time when progress is wanted (the events and
// their order are the same either way).
void run_queue(EventQueue& q, const LoopConfig& config) {
  if (!config.progress || config.end <= q.now()) {
    q.run_until(config.end);
    return;
  }
  constexpr int kSteps = 100;
  const TimePoint start = q.now();
  const Duration step = (config.end - start) / kSteps;
  for (int i = 1; i < kSteps; ++i) {
    q.run_until(start + step * i);
    config.progress(static_cast<double>(i) / kSteps);
  }
  q.run_until(config.end);
  config.progress(1.0);
}
}  // namespace

LoopResult run_vwg_loop(const display::Panel& panel, const LoopConfig& config,
                        const tracking::MotionSource& tracker) {
  if (config.beam_racing && config.compositor.enabled)
    throw std::invalid_argument("mtpsim: beam racing and a compositor cannot both be enabled");
  LoopResult result;
  if (config.beam_racing) {
    run_beam_racing(panel, config, tracker, result);
    result.presentation.arrangement = "beam_racing";
    result.presentation.present_mode = "front_buffer";
  } else if (config.compositor.enabled) {
    Composited c(panel, config, tracker);
    c.q.schedule(panel.vblank_start(0), phase::app, [&c] { c.next_frame(); });
    std::int64_t n = panel.refresh_at_or_after(panel.vblank_start(0) + config.compositor.margin);
    const TimePoint first = display::warp_start(panel, config.compositor, n);
    if (first < config.end) c.q.schedule(first, phase::compositor, [&c, n] { c.warp(n); });
    run_queue(c.q, config);
    c.pres.advance_to(config.end);
    c.out.refreshes = records_from(c.pres, config.end, [&c](const display::ScreenBand& b) {
      ShownBand s{b.line_begin, b.line_end, -1, Pose{}, TimePoint{}, false, false};
      if (b.frame_id >= 0) {
        const Composited::Warp& w = c.warps[static_cast<std::size_t>(b.frame_id)];
        s.frame_id = w.app_frame;
        s.pose = w.pose;
        s.pose_time = w.time;
        s.warped = true;
      }
      return s;
    });
    c.out.events = c.q.executed();
    result = std::move(c.out);
    result.presentation.arrangement = "compositor";
    result.presentation.present_mode = display::to_string(config.present_mode);
  } else {
    Direct d(panel, config, tracker);
    d.q.schedule(panel.vblank_start(0), phase::app, [&d] { d.next_frame(); });
    run_queue(d.q, config);
    d.pres.advance_to(config.end);
    d.out.refreshes = records_from(d.pres, config.end, [&d](const display::ScreenBand& b) {
      ShownBand s{b.line_begin, b.line_end, b.frame_id, Pose{}, TimePoint{}, false, false};
      if (b.frame_id >= 0) {
        const FrameRecord& f = d.out.frames[static_cast<std::size_t>(b.frame_id)];
        s.pose = f.render_pose;
        s.pose_time = f.pose_sample;
      }
      return s;
    });
    d.out.events = d.q.executed();
    result = std::move(d.out);
    result.presentation.arrangement = "direct";
    result.presentation.present_mode = display::to_string(config.present_mode);
  }
  finish(panel, config, result);
  return result;
}

}  // namespace mtp::sim
