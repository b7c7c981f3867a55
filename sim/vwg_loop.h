// vwg_loop.h: the virtual-world-generator frame loop, from pose sample to the lines a refresh shows.
//
// Models: the pipeline from the application to the panel, in one of three arrangements:
//   direct       the application, for each frame, waits for its pacer (if any, xrWaitFrame-like, see
//                display/frame_pacer.h), acquires a swapchain image (blocking while none is free), samples
//                the tracked pose, renders for render_time and presents; the presenter (display/presenter.h:
//                fifo, mailbox or immediate with image_count images) decides which frame each line of each
//                refresh shows, tears included.
//   compositor   the application submits finished frames to a compositor (not blocked by images; paced by
//                the pacer if enabled, else back to back) which, `margin` before every vblank, takes the
//                newest finished frame, samples the pose and warps its orientation to it in warp_time,
//                then presents to the panel through the presenter (display/compositor_timing.h).
//   beam racing  front-buffer rendering: every refresh is rendered in slices just ahead of the beam, each
//                for the pose at its start, for render_time / slices each (display/beam_racing.h); each
//                slice is one FrameRecord. Every line shows the newest write to its slice done before the
//                beam read it (display/front_buffer.h): a late slice leaves its first lines showing what
//                the buffer held, the same slice of the newest earlier refresh done by then. A refresh
//                whose scanout ends while the GPU is still busy is dropped (no slice rendered, every line
//                stale), which keeps a GPU slower than the panel from falling ever further behind.
// Output: what each application frame (or slice) did, and for every refresh which frame (and which pose
// and pose time) each band of lines shows, and the count of simulation steps that ran
// (LoopResult::events: queue events, or beam racing's refreshes and slices). Metrics (MTP error against
// ground truth at the photon time of each line) are computed from these records in experiment.cpp. Cost:
// linear in the frames presented plus the bands (tear lines) recorded, one event per frame, however short the
// render time (display/presenter.h: a refresh holds at most one band per line). Ignores: render-time
// variation (render_time is fixed), GPU sharing between the app and the compositor.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "display/beam_racing.h"
#include "display/compositor_timing.h"
#include "display/frame_pacer.h"
#include "display/panel.h"
#include "display/presentation_stats.h"
#include "display/presenter.h"
#include "sim/core/pose.h"
#include "sim/core/time.h"
#include "tracking/motion_source.h"

namespace mtp::sim {

struct LoopConfig {
  Duration render_time = Duration::ms(8);  // application CPU+GPU time per frame ([app] render_time_ms)
  int image_count = 2;                     // swapchain images (2: double buffering), 2..16
  TimePoint end = TimePoint::origin() + Duration::s(10);  // no frame starts at or after this time
  display::PresentMode present_mode = display::PresentMode::fifo;
  display::CompositorConfig compositor;  // enabled: the compositor arrangement
  display::PacerConfig pacer;            // enabled: frames start when the pacer says
  bool beam_racing = false;              // the beam racing arrangement
  display::BeamRacingConfig beam;
  // Called with the fraction of the simulated span done (0..1], a hundred times per run; for progress
  // reports on long runs. Does not change the run.
  std::function<void(double)> progress;
};

// One application frame (or, with beam racing, one slice). frame_id is its index in LoopResult::frames.
struct FrameRecord {
  std::int64_t frame_id = 0;
  TimePoint start;                  // the app got an image and began the frame
  TimePoint pose_sample;            // when the tracked pose was read
  TimePoint render_done;            // = present (or submit) time
  Pose render_pose;                 // the pose the frame was rendered for
  std::int64_t first_refresh = -1;  // first refresh that showed it; -1: never shown (dropped)
  int times_shown = 0;              // refreshes that showed any of its lines
  // Pacing: the refresh the pacer aimed the frame at and the display time it predicted (photon time of
  // the middle line); target_refresh -1 when no pacer ran.
  std::int64_t target_refresh = -1;
  TimePoint predicted_display;
  int slice = -1;  // beam racing: the slice index within its refresh (target_refresh); -1 otherwise
};

// A band of scanout lines [line_begin, line_end) of one refresh that shows one frame.
struct ShownBand {
  int line_begin = 0, line_end = 0;
  std::int64_t frame_id = -1;  // -1: nothing presented yet (the band shows black)
  Pose pose;                   // the orientation the shown pixels were rendered (or warped) for
  TimePoint pose_time;         // when that pose was sampled
  bool warped = false;         // the pose is a compositor warp's, not the frame's render pose
  bool stale = false;          // beam racing: these lines show an earlier refresh's slice (or nothing)
};

// One refresh of the panel.
struct RefreshRecord {
  std::int64_t refresh = 0;
  TimePoint vblank;
  std::vector<ShownBand> bands;  // in line order, covering every line
  bool repeat = false;           // every line shows the frame the previous refresh ended with
  std::vector<int> tear_lines;   // vsync off: lines where a swap during the scanout started a new band
  int late_slices = 0;           // beam racing
  bool dropped = false;          // beam racing: the GPU was busy past the scanout's end; no slice rendered
};

// How the presentation went, over every refresh of the run (warm-up included).
struct PresentationReport {
  std::string arrangement;  // "direct", "compositor" or "beam_racing"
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

// Runs the loop until config.end: refreshes whose vblank is before it, frames started before it.
// Throws std::invalid_argument on an inconsistent config (beam racing with a compositor).
LoopResult run_vwg_loop(const display::Panel& panel, const LoopConfig& config,
                        const tracking::MotionSource& tracker);

}  // namespace mtp::sim
