// experiment.h: an MTP-latency experiment, from its TOML file to its results.
//
// Models: one run of the pipeline (motion source -> tracker -> VWG frame loop -> panel) over a simulated
// span, and the number it exists for: the MTP error, the angle between the orientation a displayed
// line was rendered (or warped) for and the true orientation at that line's photon time, in pixels
// through the display's pixels per degree (model notes §7.4: error = d·ω·ℓ for a constant turn).
// Per displayed refresh it is measured at the reference line (the panel's middle line, the view
// centre); per line at an evenly spaced subset of lines ([metrics] lines). Refreshes before the warm-up
// time, or showing no frame yet, are not measured. Deterministic: the same file and seed give
// byte-identical results.
//
// Keys of [experiment]: name (string, default the file's stem), duration_s (number, 10, > 0),
// warmup_s (number, 0.2, >= 0, < duration_s), seed (integer, 1, >= 0).
// Keys of [app]: render_time_ms (number, 8, > 0), image_count (integer, 2, 2..3).
// The [motion], [display] and [tracker] tables: sim/motion_config.h, sim/display_config.h,
// sim/tracker_config.h.
// Keys of [metrics]: pixels_per_degree (number, 15, > 0), lines (integer, 32, 0 = every line),
//   rows_csv (bool, true).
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
#include "sim/metrics/distribution.h"
#include "sim/motion_config.h"
#include "sim/vwg_loop.h"

namespace mtp::sim {

// The layout of summary.json, raised whenever a key changes meaning or moves, so scripts can tell
// formats apart. 1: summary.json lists its "files"; absent statistics are null.
inline constexpr int kSummarySchemaVersion = 1;

struct ExperimentSpec {
  std::filesystem::path file;
  std::string name;
  std::uint64_t seed = 1;
  Duration duration = Duration::s(10);
  Duration warmup = Duration::ms(200);
  double pixels_per_degree = 15.0;
  int metric_lines = 32;
  bool rows_csv = true;
  bool bands_csv = true;
  display::PanelConfig panel;
  LoopConfig loop;
  MotionSetup motion;
  std::unique_ptr<tracking::MotionSource> tracker;  // null: the app reads ground truth
  nlohmann::json config_as_read;
  std::vector<std::filesystem::path> inputs;  // the config and every file it reads (outputs may not hold them)
  // Progress of a run: (stage, fraction done), stage "simulating" then "measuring". Optional.
  std::function<void(const char* stage, double done)> progress;
};

// A seed as the CLI takes it: decimal digits only, in [0, 2^63 - 1] (the range the TOML's
// experiment.seed takes); nullopt otherwise.
std::optional<std::uint64_t> parse_seed(const std::string& text);
std::string seed_range_text();  // "a seed is a decimal integer in [0, 9223372036854775807]"

// Why `name` cannot name an experiment (its results folder results/<name>), or "" when it can: a plain
// name, not a path (no separator, not "." or "..", no leading '.', no control characters).
std::string why_not_a_name(const std::string& name);

// Parses and validates the file completely (unknown keys included) before any work; throws
// config::ConfigError naming file, line and key.
ExperimentSpec load_experiment(const std::filesystem::path& file, std::optional<std::uint64_t> seed_override = {});

// One measured refresh.
struct DisplayedFrame {
  std::int64_t refresh = 0;
  std::int64_t frame_id = 0;  // the frame shown on the reference line
  bool repeat = false;
  int bands = 1, tear_lines = 0;      // bands of lines showing different frames; tears (vsync off)
  bool warped = false, stale = false;  // the reference line's band: late-warped; a late beam-racing slice
  TimePoint vblank, pose_time, photon_time;
  std::optional<TimePoint> predicted_display;  // the pacer's prediction for the frame, if it ran
  double latency_ms = 0;
  // The latency in named spans, which add up to latency_ms: pose sample -> present (application;
  // 0 for a pose taken after the present, by a late warp), -> the reference line's write time (queue
  // and scanout above the line), -> photon time (pixel switching and persistence).
  double app_ms = 0, wait_ms = 0, display_ms = 0;
  double error_deg = 0;
  double error_px = 0;
};

// One band of lines of one refresh showing one frame (vsync off: the tear lines are band boundaries).
struct BandRow {
  std::int64_t refresh = 0;
  int line_begin = 0, line_end = 0;  // [begin, end), in scanout order
  std::int64_t frame_id = -1;        // -1: nothing presented yet
  TimePoint pose_time;
  bool warped = false, stale = false;
};

struct LineStats {
  int line = 0;      // in scanout order
  int physical = 0;  // its row (column for a sideways panel)
  std::string eye;   // left, right or both
  Distribution error_px;
  Distribution latency_ms;
};

struct ExperimentResult {
  std::vector<DisplayedFrame> frames;
  std::vector<LineStats> lines;
  std::vector<BandRow> bands;  // every band of every refresh after the warm-up (when bands_csv)
  Distribution error_px, latency_ms;
  Distribution app_ms, wait_ms, display_ms;
  PresentationReport presentation;  // repeated/dropped frames, tears, judder, warps, slices, pacer
  int reference_line = 0;           // the line per-refresh metrics are measured on (the middle line)
  std::uint64_t events = 0;         // the simulation steps that ran: LoopResult::events (sim/vwg_loop.h)
};

ExperimentResult run_experiment(const ExperimentSpec& spec);

class ResultsDir;
// frames.csv, rows.csv and bands.csv (if enabled), then summary.json listing them, committed atomically.
// Make `out` before the run (ResultsDir checks the location before any work).
void write_results(const ExperimentSpec& spec, const ExperimentResult& result, ResultsDir& out);
// The same into a ResultsDir made here for `dir`.
void write_results(const ExperimentSpec& spec, const ExperimentResult& result, const std::filesystem::path& dir);
nlohmann::json summary_json(const ExperimentSpec& spec, const ExperimentResult& result);
std::string frames_csv(const ExperimentResult& result);
std::string rows_csv(const ExperimentResult& result);
std::string bands_csv(const ExperimentResult& result);
// Why a run measured no refresh (empty when it measured some): the run is too short for its render
// time, or ends within the warm-up.
std::string why_nothing_measured(const ExperimentSpec& spec, const ExperimentResult& result);
// A short human-readable table of the result.
std::string result_table(const ExperimentSpec& spec, const ExperimentResult& result);

}  // namespace mtp::sim
