// The beam racing arrangement: every refresh rendered in slices just ahead of the beam (vwg_loop.h).
// Computed refresh by refresh in closed form, without the event queue.
#include <deque>
#include <vector>

#include "display/beam_racing.h"
#include "display/front_buffer.h"
#include "sim/pipeline/app_side.h"

namespace mtp::sim::detail {

void run_beam_racing(const display::Panel& panel, const LoopConfig& cfg, Stages& stages, Emitter& out,
                     LoopSummary& summary) {
  PresentationReport& report = summary.presentation;
  const int slices = cfg.beam.slices;
  PoseReader reader(stages);
  display::FrontBuffer buffer(panel, slices);
  TimePoint gpu_free = TimePoint::min();
  std::vector<Duration> times(static_cast<std::size_t>(slices));
  for (std::int64_t n = 0; panel.vblank_start(n) < cfg.end; ++n) {
    if (cfg.progress && n % 1000 == 0)
      cfg.progress(std::min(1.0, (panel.vblank_start(n) - panel.vblank_start(0)).seconds() /
                                     (cfg.end - panel.vblank_start(0)).seconds()));
    // One frame's render time per refresh, split evenly over its slices.
    const Duration frame = std::max(kMinRenderTime, stages.render_cost.frame_time(n));
    std::fill(times.begin(), times.end(), frame / slices);
    // No runs: the GPU was still busy with earlier refreshes when this one's scanout ended (dropped).
    const std::vector<display::SliceRun> runs = display::race_refresh(panel, n, cfg.beam, times, gpu_free);
    RefreshRecord rr;
    rr.refresh = n;
    rr.vblank = panel.vblank_start(n);
    rr.dropped = runs.empty();
    for (const display::SliceRun& s : runs) {
      FrameRecord f;
      f.start = f.pose_sample = s.start;
      f.render_done = s.done;
      f.target_refresh = n;
      f.slice = s.slice;
      // The slice's pose, predicted for the photon time of its middle line.
      f.target_display = panel.photon_time(n, (s.line_begin + s.line_end) / 2);
      const ShownPose p = reader.read(s.start, f.target_display);
      f.render_pose = p.first;
      f.use = p.use;
      f.use.done = s.done;
      const FrameRecord& added = out.add_frame(f);
      buffer.write(s.slice, added.frame_id, s.done);
      gpu_free = s.done;
    }
    // Each line shows the newest slice write done before the beam read it; lines showing anything but
    // this refresh's own slice (an earlier refresh's, or nothing yet) are stale.
    for (const display::ScreenBand& b : buffer.scan(n)) {
      ShownBand band;
      band.line_begin = b.line_begin;
      band.line_end = b.line_end;
      band.frame_id = b.frame_id;
      band.stale = true;
      if (b.frame_id >= 0) {
        const FrameRecord& f = out.frame(b.frame_id);
        band.pose = f.render_pose;
        band.pose_time = f.pose_sample;
        band.shown.first = band.shown.last = f.render_pose;
        band.shown.use = f.use;
        band.stale = f.target_refresh != n;
      }
      if (band.stale) report.stale_lines += band.line_end - band.line_begin;
      rr.bands.push_back(band);
    }
    buffer.forget_before(panel.scanout_start(n + 1));
    rr.late_slices = display::late_slices(runs);
    report.slices += static_cast<std::int64_t>(runs.size());
    report.late_slices += rr.late_slices;
    if (rr.dropped) report.dropped_slices += slices;
    // What ran, in the events an event-driven run would have had: this refresh's scanout and each
    // slice rendered (see LoopResult::events).
    summary.events += 1 + static_cast<std::uint64_t>(runs.size());
    out.emit(std::move(rr));
  }
  if (cfg.progress) cfg.progress(1.0);
  report.arrangement = "beam_racing";
  report.present_mode = "front_buffer";
}

}  // namespace mtp::sim::detail
