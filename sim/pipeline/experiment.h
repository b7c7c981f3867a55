// experiment.h: an MTP-latency experiment, from its stages to its results.
// Models: one run of the pipeline (true motion -> tracker -> predictor -> VWG frame loop with its render
// cost and warp -> panel) over a simulated span, and the MTP error of displayed pixels in pixels
// (sim/metrics/mtp_error.h) beside the small-angle value, with the latency from the sensor sample behind
// the shown pose to the photon in named spans (DisplayedFrame). Refreshes are streamed as they complete
// into constant-memory statistics (streaming_stats.h). The same file and seed give byte-identical results.
// Ignores: refreshes before the warm-up or showing no frame yet (not measured). Keys: README.md, or
// `mtpsim keys`. Source: notes §7.4; docs/models.md, "Latency, scanout and presentation".
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "display/panel.h"
#include "render/scene.h"
#include "sim/metrics/distribution.h"
#include "sim/metrics/mtp_error.h"
#include "sim/pipeline/motion_setup.h"
#include "sim/pipeline/render_cost.h"
#include "sim/pipeline/render_registry.h"
#include "sim/pipeline/timeline.h"
#include "sim/pipeline/vwg_loop.h"
#include "sim/pipeline/warp.h"
#include "tracking/predictor.h"
#include "tracking/tracker.h"

namespace mtp::sim {

// The streamed statistics' absolute resolution: errors below a thousandth of a pixel and times below a
// nanosecond count as zero (their quantiles are within that of the exact ones; see streaming_stats.h).
inline constexpr double kPixelResolution = 1e-3, kMsResolution = 1e-6;
// A refresh "reuses" its frame when that frame was submitted longer than this before the swap (ILLIXR's
// reading of its logs: shown again rather than new, at 120 Hz).
inline constexpr double kReusedAfterMs = 6.0;

// Builds the stateful stages of one run (each run steps its own).
struct StageFactory {
  std::function<std::unique_ptr<tracking::Tracker>(const tracking::MotionSource& truth)> tracker;
  std::function<std::unique_ptr<tracking::Predictor>()> predictor;
  std::function<std::unique_ptr<RenderCost>(std::uint64_t seed)> render_cost;
  WarpKind warp = WarpKind::orientation;  // compositor only
  Viewpoints viewpoints;                  // warp = nearest_viewpoint
  // A live tracker ([tracker] kind = "hid") records what it receives: told the file (in the results
  // folder, named live_capture) before a run. Empty for every other tracker.
  std::function<void(const std::filesystem::path& file)> record_live;
  static constexpr const char* live_capture = "hid_capture.pcap";
  nlohmann::json report = nlohmann::json::object();  // what each stage is, for summary.json
};

// Per displayed refresh the error is measured on the reference line (the panel's middle line, the view
// centre): the largest over that line's points; per line on an evenly spaced subset of lines (`lines`)
// at `columns` points each.
// Where the metric looks: the eyes' projections and offsets, the depth of the scene points, and the
// points per measured line.
struct MetricSpec {
  double pixels_per_degree = 15.0;  // centre value of eye 0 (derived from the FOV when that is given)
  int lines = 32;                   // measured lines per refresh, 0 = every line
  int columns = 1;                  // points per measured line
  std::shared_ptr<const metrics::ErrorModel> model;  // the eyes (set by the loader)
  bool both_eyes = false;  // a line shared by both eyes is measured in each (they differ: IPD or FOV)
};

struct ExperimentSpec {
  std::filesystem::path file;
  std::string name;
  std::uint64_t seed = 1;
  Duration duration = Duration::s(10);
  Duration warmup = Duration::ms(200);
  MetricSpec metric;
  bool frames_csv = true;
  bool rows_csv = true;
  bool bands_csv = true;
  display::PanelConfig panel;
  LoopConfig loop;
  MotionSetup motion;
  std::shared_ptr<const render::Scene> scene;  // [scene]; null when the experiment declares none
  StageFactory stages;
  RenderSpec render;  // [render]: kind none draws nothing
  // [output] images: the measured refreshes whose pictures are written (their indices, and every Nth
  // refresh: refresh % images_every == 0; 0 none). Only with [render] kind other than none.
  std::vector<std::int64_t> image_refreshes;
  std::int64_t images_every = 0;
  nlohmann::json config_as_read;
  std::vector<std::filesystem::path>
      inputs;  // the config and every file it reads (outputs may not hold them)
  // Progress of a run: (stage, fraction done), stage "simulating" then "measuring". Optional.
  std::function<void(const char* stage, double done)> progress;
};

// One measured refresh in the pixels shown ([render] kind other than none; sim/pipeline/image_measure.h):
// the geometric error over the reference line's shown pixels (mean, largest), the photometric error of
// the panel against the reference bands' ideal images (mean absolute, RMS over R, G, B; PSNR), and the
// shares of the panel's pixels that are holes (a positional warp's disocclusions; outside the source).
struct ImageFrameErrors {
  double error_px = 0, error_px_max = 0;
  double mae = 0, rmse = 0, psnr_db = 0;
  double holes_disocclusion = 0, holes_outside = 0;
};

// One measured refresh.
struct DisplayedFrame {
  std::int64_t refresh = 0;
  std::int64_t frame_id = 0;  // the frame shown on the reference line
  bool repeat = false;
  int bands = 1, tear_lines = 0;       // bands of lines showing different frames; tears (vsync off)
  bool warped = false, stale = false;  // the reference line's band: late-warped; a late beam-racing slice
  TimePoint vblank, pose_time, photon_time;
  std::optional<TimePoint> predicted_display;  // the pacer's prediction for the frame, if it ran
  TimePoint sensor_time;                       // the sample behind the shown pose
  double latency_ms = 0;                       // sensor -> photon
  // The latency in named spans, which add up to latency_ms: sensor -> arrival (tracking), -> pose read
  // (staleness), -> render (or warp) done (app), -> the reference line's write time (wait: queue and
  // scanout above the line), -> photon time (display: pixel switching and persistence).
  double tracking_ms = 0, staleness_ms = 0, app_ms = 0, wait_ms = 0, display_ms = 0;
  double horizon_ms = 0;  // the prediction target minus the sensor time
  // A runtime's own spans, as ILLIXR logs them per vsync (docs/models.md, "A runtime's logged spans"), the
  // swap taken as this refresh's vblank: from the sensor sample behind the shown pose, from the pose's
  // read (the warp's, or the application's without one) and from the shown frame's submission.
  double imu_to_display_ms = 0, predict_to_display_ms = 0, render_to_display_ms = 0;
  double error_deg = 0;  // angle between shown and true orientation at the reference line
  // Projected, over the reference line's measured points ([metrics] columns across it, in each eye
  // that sees it): their mean, and their largest.
  double error_px = 0, error_px_max = 0;
  double error_angle_px = 0;              // small-angle: error_deg × centre pixels per degree
  std::optional<ImageFrameErrors> image;  // with [render] kind other than none
};

// One band of lines of one refresh showing one frame (vsync off: the tear lines are band boundaries).
struct BandRow : ShownBand {
  std::int64_t refresh = 0;
};

struct LineStats {
  int line = 0;      // in scanout order
  int physical = 0;  // its row (column for a sideways panel)
  std::string eye;   // left, right or both
  Distribution error_px;
  Distribution latency_ms;
  Distribution image_error_px;  // per measured refresh, the mean geometric error over the line's pixels
};

// The pictures of one measured refresh ([output] images), both eyes side by side (left eye left), row 0
// at the bottom: the panel as composed, the ideal images, the geometric error per pixel as a heat map
// (black 0, through red and yellow, white at heat_max_px) and the shown surface's view depth in metres
// (+inf at infinity, 0 where no surface).
struct RefreshImages {
  std::int64_t refresh = 0;
  render::ColorImage panel, ideal, heat;
  render::DepthImage depth;
  double heat_max_px = 0;
};

// Receives measured refreshes as the run goes (frames.csv, bands.csv, pictures).
class ExperimentOutput {
 public:
  virtual ~ExperimentOutput() = default;
  virtual void frame(const DisplayedFrame&) {}
  virtual void band(const BandRow&) {}
  virtual void images(const RefreshImages&) {}
};

struct ExperimentResult {
  std::vector<DisplayedFrame> frames;  // kept only by run_experiment(spec) without an output
  std::vector<LineStats> lines;
  std::vector<BandRow> bands;  // ditto, every band of every refresh after the warm-up (when bands_csv)
  std::int64_t measured = 0;   // refreshes measured
  Distribution error_px, error_px_max, error_angle_px, latency_ms;
  Distribution tracking_ms, staleness_ms, app_ms, wait_ms, display_ms, horizon_ms;
  Distribution imu_to_display_ms, predict_to_display_ms, render_to_display_ms;
  std::int64_t reused =
      0;  // measured refreshes whose frame was submitted over kReusedAfterMs before the swap
  std::uint64_t tracker_reports = 0;
  std::vector<std::pair<std::string, std::uint64_t>> tracker_counters;  // Tracker::counters() at the end
  PresentationReport presentation;  // repeated/dropped frames, tears, judder, warps, slices, pacer
  int reference_line = 0;           // the line per-refresh metrics are measured on (the middle line)
  std::uint64_t events = 0;  // the simulation steps that ran: LoopResult::events (sim/pipeline/vwg_loop.h)
  // The pixels shown ([render] kind other than none): ImageFrameErrors' distributions over refreshes,
  // the frames drawn (both eyes each) and the most frames whose images were kept at once.
  bool image = false;
  Distribution image_error_px, image_error_px_max, image_mae, image_rmse, image_psnr_db;
  Distribution holes_disocclusion, holes_outside;
  std::uint64_t frames_drawn = 0;
  std::size_t frames_kept_max = 0;
  std::vector<std::pair<std::int64_t, double>> pictures;  // [output] images: (refresh, heat_max_px)
};

// Streams measured refreshes to `out` (frames and bands not kept in the result); with `timeline`, the
// run's events in its window are written there as well (sim/pipeline/timeline.h), results unchanged.
ExperimentResult run_experiment(const ExperimentSpec& spec, ExperimentOutput& out,
                                const TimelineTarget* timeline = nullptr);
// Keeps every measured frame and band in the result (tests, small runs).
ExperimentResult run_experiment(const ExperimentSpec& spec);

// The result as files and text: sim/pipeline/experiment_summary.h (summary.json), experiment_csv.h
// (frames.csv, rows.csv, bands.csv) and experiment_table.h (the table, and why nothing was measured).

}  // namespace mtp::sim
