// app_side.h: what the three arrangements share (internal to sim/pipeline): the application's pose read
// through tracker and predictor, and the streaming of finished refreshes to the sink.
//
// Models: PoseReader, the application asking "the pose for target t" at time now: the tracker hands the
// predictor what arrived by now (every report, or the newest where the predictor needs no more), then
// the predictor answers for t. Emitter: the frames in flight (a window trimmed as refreshes complete),
// and for each finished refresh its repeat flag, the presentation counts, the pacer's prediction error,
// then the sink. Ignores: nothing beyond the arrangements' own documentation (vwg_loop.h).
#pragma once

#include <cstdint>
#include <deque>
#include <optional>

#include "display/compositor_timing.h"
#include "display/frame_pacer.h"
#include "display/panel.h"
#include "display/presentation_stats.h"
#include "display/presenter.h"
#include "sim/core/event_queue.h"
#include "sim/core/phases.h"
#include "sim/pipeline/vwg_loop.h"

namespace mtp::sim::detail {

class PoseReader {
 public:
  explicit PoseReader(Stages& stages) : stages_(stages) {}
  // The pose at `target`, asked at `now` (times asked never decrease).
  ShownPose read(TimePoint now, TimePoint target);

 private:
  Stages& stages_;
  std::optional<std::uint64_t> last_seq_;
};

class Emitter {
 public:
  Emitter(const display::Panel& panel, const LoopConfig& config, RefreshSink& sink,
          PresentationReport& report);
  FrameRecord& add_frame(FrameRecord f);  // ids 0, 1, 2, ... in order
  const FrameRecord& frame(std::int64_t id) const;
  std::int64_t frames() const { return next_id_; }
  // A finished refresh (vblank before the end), in order (its repeat flag is set here).
  void emit(RefreshRecord& r);
  // An empty record to fill and emit, holding the last one's buffers: a refresh allocates nothing.
  RefreshRecord& blank_record();
  // The buffer the presenter's finished refreshes are taken into (reused).
  std::vector<display::ScreenRefresh>& taken_refreshes() { return taken_; }
  void finish();  // the presentation counts and pacer statistics into the report

 private:
  const display::Panel& panel_;
  const LoopConfig& cfg_;
  RefreshSink& sink_;
  PresentationReport& report_;
  std::deque<FrameRecord> window_;
  std::int64_t base_ = 0, next_id_ = 0;
  display::PresentationCounter counter_;
  display::ScreenRefresh screen_;              // the refresh as the display's counts see it (reused)
  RefreshRecord record_;                       // blank_record's
  std::vector<display::ScreenRefresh> taken_;  // taken_refreshes'
  std::int64_t mid_seen_ = -1;                 // newest frame whose middle line was shown
  double prediction_sum_ = 0;
};

// The application side of the direct and compositor arrangements: pacing, the pose read, the render.
struct App {
  const display::Panel& panel;
  const LoopConfig& cfg;
  Stages& stages;
  EventQueue& q;
  Emitter& out;
  PoseReader reader;
  display::FramePacer pacer;
  std::optional<display::FrameTiming> timing;  // the pacer's answer for the frame about to start

  // `compositor`: frames are due the compositor's margin before vblank (else at vblank).
  App(const display::Panel& p, const LoopConfig& c, Stages& s, EventQueue& queue, Emitter& o, bool compositor)
      : panel(p), cfg(c), stages(s), q(queue), out(o), reader(s), pacer(p, pacer_config(p, c, compositor)) {}
  static display::PacerConfig pacer_config(const display::Panel& p, const LoopConfig& c, bool compositor) {
    display::PacerConfig pc = c.pacer;
    pc.deadline_before_vblank = compositor ? display::expected_margin(p, c.compositor) : Duration::zero();
    pc.compositor = compositor;
    return pc;
  }

  // The next frame: begun now, or scheduled by pace(), or none (past the end).
  template <class Begin>
  void next_frame(Begin begin) {
    if (pace(begin)) begin();
  }

  // Asks the pacer (if any) when to start the next frame; returns false when the frame would start too
  // late (at or after the end) or later (then `begin` is scheduled), true to begin now.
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

  // Starts a frame now: the pose for its display time, and its render time from the render cost.
  const FrameRecord& start_frame();
};

// Hands every refresh the presenter has finished (vblank before config.end; `all`: every one left) to
// the emitter, in order. Each band showing a presented id gets its shown record from `fill(id, band)`:
// what the arrangement knows of that id (an application frame, or a compositor warp of one).
template <class Fill>
void emit_finished_refreshes(display::Presenter& pres, const display::Panel& panel, const LoopConfig& config,
                             Emitter& out, bool all, Fill&& fill) {
  std::vector<display::ScreenRefresh>& taken = out.taken_refreshes();
  pres.take_final_refreshes(taken, all);
  for (display::ScreenRefresh& r : taken) {
    const TimePoint vblank = panel.vblank_start(r.refresh);
    if (vblank >= config.end) continue;
    RefreshRecord& rr = out.blank_record();
    rr.refresh = r.refresh;
    rr.vblank = vblank;
    rr.tear_lines.assign(r.tear_lines.begin(), r.tear_lines.end());
    for (const display::ScreenBand& b : r.bands) {
      ShownBand& s = rr.bands.emplace_back();
      s.line_begin = b.line_begin;
      s.line_end = b.line_end;
      s.frame_id = b.frame_id;
      if (b.frame_id >= 0) fill(b.frame_id, s);
    }
    out.emit(rr);
  }
}

// Runs q to config.end, in a hundred steps of simulated time when progress is wanted (the events and
// their order are the same either way).
void run_queue(EventQueue& q, const LoopConfig& config);

// A frame's pose as rendered: its render pose on every line, and where it came from.
inline ShownPose as_rendered(const FrameRecord& f) {
  ShownPose p;
  p.first = p.last = f.render_pose;
  p.use = f.use;
  return p;
}

// A band showing `shown` (application frame f, as rendered or warped), read at `pose_time`: its pose,
// and the pacer's display time for f where the pacer ran.
inline void show_in_band(ShownBand& s, const ShownPose& shown, TimePoint pose_time, const FrameRecord& f) {
  s.shown = shown;
  s.pose = shown.first;
  s.pose_time = pose_time;
  s.submitted = f.render_done;
  if (f.target_refresh >= 0) s.predicted_display = f.predicted_display;
}

// The direct and compositor arrangements' run once their first events are scheduled: the queue to the
// end, the presenter's last refreshes drained, and the arrangement named in the summary.
template <class Arrangement>
void run_to_end(Arrangement& a, const LoopConfig& config, LoopSummary& summary, ArrangementKind kind) {
  run_queue(a.q, config);
  a.pres.advance_to(config.end);
  a.drain(true);
  summary.events = a.q.executed();
  summary.presentation.arrangement = kind;
  summary.presentation.present_mode = display::to_string(config.present_mode);
}

// The arrangements.
void run_direct(const display::Panel& panel, const LoopConfig& config, Stages& stages, Emitter& out,
                LoopSummary& summary);
void run_compositor(const display::Panel& panel, const LoopConfig& config, Stages& stages, Emitter& out,
                    LoopSummary& summary);
void run_beam_racing(const display::Panel& panel, const LoopConfig& config, Stages& stages, Emitter& out,
                     LoopSummary& summary);

}  // namespace mtp::sim::detail
