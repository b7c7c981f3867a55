// The compositor arrangement: app -> (newest finished frame) -> warp -> presenter -> panel (vwg_loop.h).
#include <algorithm>
#include <cmath>
#include <deque>
#include <optional>
#include <tuple>

#include "display/compositor_timing.h"
#include "display/presenter.h"
#include "sim/core/random.h"
#include "sim/pipeline/app_side.h"

namespace mtp::sim::detail {

namespace {

struct Composited {
  struct WarpRecord {
    std::int64_t app_frame;
    ShownPose pose;
  };
  const display::Panel& panel;
  const LoopConfig& cfg;
  Stages& stages;
  Emitter& out;
  PresentationReport& report;
  EventQueue q;
  display::Presenter pres;
  App app;
  std::int64_t newest_done = -1;
  std::deque<WarpRecord> warps;  // the warps that may still be shown, from warp id warps_base
  std::int64_t warps_base = 0, warps_made = 0;
  RandomStream wake_delays;  // wake = fraction: the delays after the planned wake

  Composited(const display::Panel& p, const LoopConfig& c, Stages& s, Emitter& o, PresentationReport& r)
      : panel(p),
        cfg(c),
        stages(s),
        out(o),
        report(r),
        q(p.vblank_start(0)),
        pres(p, {c.present_mode, c.image_count}),
        app(p, c, s, q, o, /*compositor=*/true),
        wake_delays(RandomStream::for_component(c.seed, "compositor/wake")) {}

  void next_frame() {
    app.next_frame([this] { begin(); });
  }
  void begin() {
    if (q.now() >= cfg.end) return;
    const FrameRecord& f = app.start_frame();
    q.schedule(f.render_done, phase::app, [this, id = f.frame_id, render = f.render_done - f.start] {
      newest_done = id;
      app.pacer.report_render(render);
      next_frame();
    });
  }
  // wake = fraction: the wake after a swap at vblank `swap` (its planned time plus the drawn delay, never
  // before the swap), and the refresh it warps for (the first whose vblank is after it).
  std::pair<TimePoint, std::int64_t> fraction_wake(std::int64_t swap) {
    const display::CompositorConfig& c = cfg.compositor;
    const double delay_ns = wake_delays.normal(static_cast<double>(c.wake_delay.count_ns()),
                                               static_cast<double>(c.wake_jitter.count_ns()));
    const TimePoint wake = std::max(display::fraction_wake(panel, c, swap) +
                                        Duration::ns(static_cast<std::int64_t>(std::llround(delay_ns))),
                                    panel.vblank_start(swap));
    return {wake, panel.clock().index_after(wake)};
  }
  // The next warp: margin before the next vblank, or the fraction wake after this one's swap (the vblank
  // its output, done at `done`, is latched at).
  void schedule_next_warp(std::int64_t n, TimePoint done) {
    TimePoint next = display::warp_start(panel, cfg.compositor, n + 1);
    std::int64_t next_n = n + 1;
    if (cfg.compositor.wake == display::CompositorWake::fraction)
      std::tie(next, next_n) = fraction_wake(display::refresh_showing_output_done_at(panel, done));
    if (next < cfg.end) q.schedule(next, phase::compositor, [this, next_n] { warp(next_n); });
  }
  void warp(std::int64_t n) {
    schedule_next_warp(n, q.now() + cfg.compositor.warp_time);
    if (newest_done < 0) return;
    const ShownPose rendered = as_rendered(out.frame(newest_done));
    const TimePoint now = q.now();
    ShownPose shown = stages.warp.warp(
        rendered, [this, now](TimePoint target) { return app.reader.read(now, target); }, panel, n);
    const TimePoint done = now + cfg.compositor.warp_time;
    if (stages.warp.kind() != WarpKind::none) shown.use.done = done;
    const std::int64_t id = warps_made++;
    warps.push_back({newest_done, shown});
    q.schedule(done, phase::compositor, [this, id, n] {
      const std::optional<int> image = pres.acquire(q.now());
      if (!image) {  // every compositor image is queued or on screen: this warp is lost
        ++report.lost_warps;
        return;
      }
      pres.present(q.now(), *image, id);
      app.pacer.report_compositor(cfg.compositor.warp_time);
      ++report.warps;
      if (q.now() >= panel.vblank_start(n)) ++report.late_warps;
      drain(false);
    });
  }
  // Hands every finished refresh to the emitter: each band shows a warp (of an application frame); the
  // warps before the oldest one the newest refresh shows can no longer be shown and are let go.
  void drain(bool all) {
    std::int64_t oldest_warp = -1;
    emit_finished_refreshes(pres, panel, cfg, out, all, [this, &oldest_warp](std::int64_t id, ShownBand& s) {
      const WarpRecord& w = warps[static_cast<std::size_t>(id - warps_base)];
      if (oldest_warp < 0 || id < oldest_warp) oldest_warp = id;
      s.frame_id = w.app_frame;
      show_in_band(s, w.pose, w.pose.use.read, out.frame(w.app_frame));
      s.warped = stages.warp.kind() != WarpKind::none;
    });
    while (oldest_warp >= 0 && warps_base < oldest_warp && !warps.empty()) {
      warps.pop_front();
      ++warps_base;
    }
  }
};

}  // namespace

void run_compositor(const display::Panel& panel, const LoopConfig& config, Stages& stages, Emitter& out,
                    LoopSummary& summary) {
  Composited c(panel, config, stages, out, summary.presentation);
  c.q.schedule(panel.vblank_start(0), phase::app, [&c] { c.next_frame(); });
  std::int64_t n = panel.refresh_at_or_after(panel.vblank_start(0) + config.compositor.margin);
  TimePoint first = display::warp_start(panel, config.compositor, n);
  if (config.compositor.wake == display::CompositorWake::fraction)
    std::tie(first, n) = c.fraction_wake(0);  // as if a swap at the first vblank
  if (first < config.end) c.q.schedule(first, phase::compositor, [&c, n] { c.warp(n); });
  run_to_end(c, config, summary, ArrangementKind::compositor);
}

}  // namespace mtp::sim::detail
