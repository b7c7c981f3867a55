// The beam racing arrangement: every refresh rendered in slices just ahead of the beam (vwg_loop.h).
// Computed refresh by refresh in closed form, without the event queue.
#include <algorithm>
#include <optional>
#include <vector>

#include "display/beam_racing.h"
#include "sim/pipeline/app_side.h"

namespace mtp::sim::detail {

void run_beam_racing(const display::Panel& panel, const LoopConfig& cfg, Stages& stages, Emitter& out,
                     LoopSummary& summary) {
  PresentationReport& report = summary.presentation;
  const int slices = cfg.beam.slices;
  PoseReader reader(stages);
  display::BeamRacer racer(panel, cfg.beam);
  std::vector<Duration> times(static_cast<std::size_t>(slices));
  // Each line shows the newest slice write done before the beam read it, of any refresh: refresh n+1's
  // first slices may land while refresh n's last lines are read (a tear), so refresh n's lines are read
  // once refresh n+1 is raced. Lines showing an earlier refresh's slice, or nothing yet, are stale.
  auto read_lines = [&](RefreshRecord& rr) {
    for (const display::ScreenBand& b : racer.shown(rr.refresh)) {
      ShownBand band;
      band.line_begin = b.line_begin;
      band.line_end = b.line_end;
      band.frame_id = b.frame_id;
      band.stale = true;
      if (b.frame_id >= 0) {
        const FrameRecord& f = out.frame(b.frame_id);
        band.pose = f.render_pose;
        band.pose_time = f.pose_sample;
        band.submitted = f.render_done;
        band.shown.first = band.shown.last = f.render_pose;
        band.shown.use = f.use;
        band.stale = f.target_refresh < rr.refresh;
        if (f.target_refresh > rr.refresh && b.line_begin > 0) rr.tear_lines.push_back(b.line_begin);
      }
      if (band.stale) report.stale_lines += band.line_end - band.line_begin;
      rr.bands.push_back(band);
    }
  };
  std::optional<RefreshRecord> pending;  // raced, read once the next refresh is raced
  for (std::int64_t n = 0; panel.vblank_start(n) < cfg.end; ++n) {
    if (cfg.progress && n % 1000 == 0)
      cfg.progress(std::min(1.0, (panel.vblank_start(n) - panel.vblank_start(0)).seconds() /
                                     (cfg.end - panel.vblank_start(0)).seconds()));
    // One frame's render time per refresh, split evenly over its slices.
    const Duration frame = std::max(kMinRenderTime, stages.render_cost.frame_time(n));
    std::fill(times.begin(), times.end(), frame / slices);
    // No runs: the GPU was still busy with earlier refreshes when this one's scanout ended (dropped).
    const std::vector<display::SliceRun> runs = racer.race(times);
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
      out.add_frame(f);  // its id is the racer's slice number (both count slices in render order)
    }
    rr.late_slices = display::late_slices(runs);
    report.slices += static_cast<std::int64_t>(runs.size());
    report.late_slices += rr.late_slices;
    if (rr.dropped) report.dropped_slices += slices;
    // What ran, in the events an event-driven run would have had: this refresh's scanout and each
    // slice rendered (see LoopResult::events).
    summary.events += 1 + static_cast<std::uint64_t>(runs.size());
    if (pending) {
      read_lines(*pending);
      out.emit(*pending);
    }
    pending = std::move(rr);
  }
  if (pending) {
    read_lines(*pending);
    out.emit(*pending);
  }
  if (cfg.progress) cfg.progress(1.0);
  report.arrangement = ArrangementKind::beam_racing;
  report.present_mode = "front_buffer";
}

}  // namespace mtp::sim::detail
