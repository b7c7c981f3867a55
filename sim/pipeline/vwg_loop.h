// vwg_loop.h: the virtual-world-generator frame loop, from tracker reports to the lines a refresh shows.
// Models: the chain tracker (tracking/tracker.h) -> predictor (tracking/predictor.h) -> render cost
// (render_cost.h) -> compositor warp (warp.h) -> presentation and panel (display/), each stage behind one
// interface, the application seeing only what the tracker delivered by the time it asks; three
// arrangements (run_pipeline): direct, compositor, beam racing. Output is streamed to a RefreshSink, so
// memory is bounded by the frames in flight; cost is linear in frames presented plus bands (tear lines).
// Ignores: GPU sharing between the app and the compositor.
// Source: notes §7.4; docs/models.md, "Latency, scanout and presentation".
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "display/beam_racing.h"
#include "display/compositor_timing.h"
#include "display/frame_pacer.h"
#include "display/panel.h"
#include "display/presentation_stats.h"
#include "display/presenter.h"
#include "sim/core/enum_names.h"
#include "sim/core/pose.h"
#include "sim/core/time.h"
#include "sim/pipeline/render_cost.h"
#include "sim/pipeline/warp.h"
#include "tracking/motion_source.h"
#include "tracking/predictor.h"
#include "tracking/tracker.h"

namespace mtp::sim {

struct LoopConfig {
  // The render cost stage's mean, for run_vwg_loop (a fixed cost) and the pacer's first estimate.
  Duration render_time = Duration::ms(8);
  int image_count = 2;      // swapchain images (2: double buffering), 2..16
  int views_per_frame = 1;  // images rendered per frame (nearest_viewpoint): × render time
  TimePoint end = TimePoint::origin() + Duration::s(10);  // no frame starts at or after this time
  display::PresentMode present_mode = display::PresentMode::fifo;
  display::CompositorConfig compositor;  // enabled: the compositor arrangement
  display::PacerConfig pacer;            // enabled: frames start when the pacer says
  bool beam_racing = false;              // the beam racing arrangement
  std::uint64_t seed = 1;                // the experiment's: seeds the compositor's wake-up delays
  display::BeamRacingConfig beam;
  // Called with the fraction of the simulated span done (0..1], a hundred times per run; for progress
  // reports on long runs. Does not change the run.
  std::function<void(double)> progress;
};

// One application frame (or, with beam racing, one slice). frame_id is its index in LoopResult::frames.
struct FrameRecord {
  std::int64_t frame_id = 0;
  TimePoint start;                  // the app got an image and began the frame
  TimePoint pose_sample;            // when the pose was read (= use.read)
  TimePoint render_done;            // = present (or submit) time
  Pose render_pose;                 // the pose the frame was rendered for
  PoseUse use;                      // the report behind it, and the prediction horizon
  TimePoint target_display;         // the display time the pose was predicted for
  std::int64_t first_refresh = -1;  // first refresh that showed it; -1: never shown (dropped)
  int times_shown = 0;              // refreshes that showed any of its lines
  // Pacing: the refresh the pacer aimed the frame at and the display time it predicted (photon time of
  // the middle line); target_refresh -1 when no pacer ran.
  std::int64_t target_refresh = -1;
  TimePoint predicted_display;
  int slice = -1;  // beam racing: the slice index within its refresh (target_refresh); -1 otherwise
};

// A band of scanout lines [line_begin, line_end) of one refresh that shows one frame: the display's band
// (lines and frame; frame_id -1: nothing presented yet, the band shows black) with what the frame shows.
struct ShownBand : display::ScreenBand {
  Pose pose;            // the pose the shown pixels were rendered (or warped) for (its first line)
  TimePoint pose_time;  // when that pose was read (= shown.use.read)
  TimePoint submitted;  // when the application frame shown was done (its render_done: presented or submitted)
  ShownPose shown;      // the pose per line, and where it came from
  std::optional<TimePoint> predicted_display;  // the pacer's display time for the frame, if it ran
  bool warped = false;                         // the pose is a compositor warp's, not the frame's render pose
  bool stale = false;  // beam racing: these lines show an earlier refresh's slice (or nothing)
};

// One refresh of the panel.
struct RefreshRecord {
  std::int64_t refresh = 0;
  TimePoint vblank;
  std::vector<ShownBand> bands;  // in line order, covering every line
  bool repeat = false;           // every line shows the frame the previous refresh ended with
  std::vector<int> tear_lines;   // lines where a new band starts mid-scanout: a swap with vsync off, or a
                                 // beam-racing slice of the next refresh landing before the beam reads it
  int late_slices = 0;           // beam racing
  bool dropped = false;          // beam racing: the GPU was busy past the scanout's end; no slice rendered
};

// The frame loop's arrangements (direct.cpp, compositor.cpp, beam_racing.cpp), named as summary.json's
// presentation.arrangement names them.
enum class ArrangementKind { direct, compositor, beam_racing };
inline constexpr EnumNames<ArrangementKind, 3> kArrangementNames{
    {{ArrangementKind::direct, "direct"},
     {ArrangementKind::compositor, "compositor"},
     {ArrangementKind::beam_racing, "beam_racing"}}};
inline std::string_view to_string(ArrangementKind k) {
  return name_of(kArrangementNames, k);
}

// How the presentation went, over every refresh of the run (warm-up included).
struct PresentationReport {
  ArrangementKind arrangement = ArrangementKind::direct;
  std::string present_mode;
  display::PresentationStats stats;        // repeated/dropped frames, tears, judder (frames: app frames)
  std::int64_t warps = 0, late_warps = 0;  // compositor outputs; those done at or after their vblank
  std::int64_t lost_warps = 0;             // compositor warps done when no swapchain image was free
  // Beam racing: slices rendered, those late, slices of dropped refreshes (not rendered), and lines that
  // showed an earlier refresh's slice (or nothing), over all refreshes.
  std::int64_t slices = 0, late_slices = 0, dropped_slices = 0, stale_lines = 0;
  // Pacer: paced frames whose middle line was shown, and the error of their predicted display time (the
  // photon time of the middle line on the first refresh whose middle line shows the frame, minus it).
  std::int64_t paced_frames_shown = 0;
  double prediction_error_ms_mean = 0;
  double prediction_error_ms_max_abs = 0;
};

struct LoopResult {
  std::vector<FrameRecord> frames;
  std::vector<RefreshRecord> refreshes;
  // The simulation steps that ran (the work of the run, for rates such as events per second):
  //   direct, compositor  the events the event queue executed (the app's start, frames done, blocked
  //                       acquires retried at vblanks, pacer wake-ups, warps started and done);
  //   beam racing         computed refresh by refresh in closed form, without the queue: one per
  //                       refresh raced (dropped ones included) plus one per slice rendered, the events
  //                       an event-driven run would have executed. A GPU that keeps up renders every
  //                       slice: refreshes x (slices + 1).
  std::uint64_t events = 0;
  PresentationReport presentation;
};

// The stages of one run. The tracker, predictor and render cost are stepped by the run.
struct Stages {
  tracking::Tracker& tracker;
  tracking::Predictor& predictor;
  RenderCost& render_cost;
  const Warp& warp;  // used by the compositor arrangement
};

// Receives the run as it goes: every frame (or slice) when it starts, every refresh (vblank before the
// end) once final, in order.
class RefreshSink {
 public:
  virtual ~RefreshSink() = default;
  virtual void frame(const FrameRecord&) {}
  virtual void refresh(const RefreshRecord& r) = 0;
};

struct LoopSummary {
  std::uint64_t events = 0;  // LoopResult::events
  std::int64_t frames = 0;   // frames (or slices) started
  PresentationReport presentation;
};

// The arrangements, one file each:
//   direct (direct.cpp): per frame the app waits for its pacer (if any, display/frame_pacer.h), acquires
//     a swapchain image (blocking while none is free), asks its predictor for the pose at the frame's
//     display time (the pacer's, or the photon time of the middle line of the refresh it should reach),
//     renders for the render cost's time and presents; the presenter (display/presenter.h: fifo, mailbox
//     or immediate with image_count images) decides which frame each line of each refresh shows.
//   compositor (compositor.cpp): the app submits finished frames (not blocked by images; paced if the
//     pacer is on, else back to back); `margin` before every vblank the compositor takes the newest, warps
//     it (warp.h) in warp_time and presents it (display/compositor_timing.h).
//   beam racing (beam_racing.cpp): every refresh rendered in slices just ahead of the beam, each for the
//     pose predicted at its start for its middle line's photon time, for render time / slices each
//     (display/beam_racing.h), one FrameRecord per slice; each line shows the newest write to its slice
//     done before the beam read it (display/front_buffer.h); a refresh whose scanout ends while the GPU is
//     busy is dropped.
// Cost: one event per frame however short the render time (beam racing: none, in closed form).
// Runs the pipeline until config.end: refreshes whose vblank is before it, frames started before it.
// Throws std::invalid_argument on an inconsistent config (beam racing with a compositor).
LoopSummary run_pipeline(const display::Panel& panel, const LoopConfig& config, Stages stages,
                         RefreshSink& sink);

// Records everything: run_pipeline with an ideal tracker read continuously (the truth at the time of
// asking, zero latency), the `none` predictor, a fixed render cost of config.render_time and, for the
// compositor, the orientation warp; every frame's times_shown and first_refresh filled in.
LoopResult run_vwg_loop(const display::Panel& panel, const LoopConfig& config,
                        const tracking::MotionSource& tracker);
// The same with the caller's stages.
LoopResult run_vwg_loop(const display::Panel& panel, const LoopConfig& config, Stages stages);

}  // namespace mtp::sim
