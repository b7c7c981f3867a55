// The direct arrangement: app -> presenter -> panel (vwg_loop.h).
#include <optional>

#include "display/presenter.h"
#include "sim/pipeline/app_side.h"

namespace mtp::sim::detail {

namespace {

struct Direct {
  const display::Panel& panel;
  const LoopConfig& cfg;
  Stages& stages;
  Emitter& out;
  EventQueue q;
  display::Presenter pres;
  App app;

  Direct(const display::Panel& p, const LoopConfig& c, Stages& s, Emitter& o)
      : panel(p), cfg(c), stages(s), out(o), q(p.vblank_start(0)), pres(p, {c.present_mode, c.image_count}),
        app(p, c, s, q, o, [&] {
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
      const TimePoint next = panel.vblank_start(panel.clock().index_after(q.now()));
      if (next < cfg.end) q.schedule(next, phase::app, [this] { begin(); });
      return;
    }
    const FrameRecord& f = app.start_frame();
    q.schedule(f.render_done, phase::app, [this, img = *image, id = f.frame_id, render = f.render_done - f.start] {
      pres.present(q.now(), img, id);
      app.pacer.report_render(render);
      drain(false);
      next_frame();
    });
  }
  // Hands every refresh the presenter has finished (vblank before the end) to the emitter.
  void drain(bool all) {
    for (display::ScreenRefresh& r : pres.take_final_refreshes(all)) {
      const TimePoint vblank = panel.vblank_start(r.refresh);
      if (vblank >= cfg.end) continue;
      RefreshRecord rr;
      rr.refresh = r.refresh;
      rr.vblank = vblank;
      rr.tear_lines = std::move(r.tear_lines);
      rr.bands.reserve(r.bands.size());
      for (const display::ScreenBand& b : r.bands) {
        ShownBand s;
        s.line_begin = b.line_begin;
        s.line_end = b.line_end;
        s.frame_id = b.frame_id;
        if (b.frame_id >= 0) {
          const FrameRecord& f = out.frame(b.frame_id);
          s.shown.first = s.shown.last = f.render_pose;
          s.shown.use = f.use;
          s.pose = f.render_pose;
          s.pose_time = f.pose_sample;
          if (f.target_refresh >= 0) s.predicted_display = f.predicted_display;
        }
        rr.bands.push_back(std::move(s));
      }
      out.emit(std::move(rr));
    }
  }
};

}  // namespace

void run_direct(const display::Panel& panel, const LoopConfig& config, Stages& stages, Emitter& out,
                LoopSummary& summary) {
  Direct d(panel, config, stages, out);
  d.q.schedule(panel.vblank_start(0), phase::app, [&d] { d.next_frame(); });
  // Refreshes are drained as frames are presented (the presenter holds at most a render time's worth of
  // them in between), and at the end.
  run_queue(d.q, config);
  d.pres.advance_to(config.end);
  d.drain(true);
  summary.events = d.q.executed();
  summary.presentation.arrangement = "direct";
  summary.presentation.present_mode = display::to_string(config.present_mode);
}

}  // namespace mtp::sim::detail
