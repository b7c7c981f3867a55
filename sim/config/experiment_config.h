// experiment_config.h: an experiment from its TOML file: every table read, checked and turned into the
// stages of a run (sim/pipeline/experiment.h).
//
// Keys of [experiment]: name (string, default the file's stem), duration_s (number, 10, > 0),
// warmup_s (number, 0.2, >= 0, < duration_s), seed (integer, 1, >= 0).
// Keys of [app]: render_time_ms (number, 8, in [0.001, 1e6]: the render cost's mean), image_count
//   (integer, 2, 2..16).
// [render_cost]: kind (string, "fixed": fixed | normal | log_normal | empirical); sd_ms (number, required
//   for normal and log_normal, >= 0); min_ms (number, 0.001, the truncation, < render_time_ms); path
//   (string, required for empirical: frame times in ms, relative to the config), column (string, "": a
//   file of bare numbers; else the header's column), order (string, "shuffle": shuffle | sequence).
// [predictor]: kind (string, "none": the newest report, held).
// [compositor] warp (string, "orientation": none | orientation | scanout_blend), with the keys of
//   sim/config/display_config.h.
// [metrics]: pixels_per_degree (number, 15, > 0: the centre value, defining a symmetric FOV over the
//   eye's resolution) or all four of fov_left_deg, fov_right_deg, fov_up_deg, fov_down_deg (numbers,
//   the left eye's XrFovf in degrees: left and down negative; the right eye mirrors it); ipd_mm (number,
//   0), neck_forward_mm and neck_up_mm (numbers, 0: the eyes' offset from the centre of rotation);
//   depth_m (number, absent = infinitely far, > 0); lines (integer, 32, 0 = every line); columns
//   (integer, 1, 1..64: points per measured line); frames_csv, rows_csv, bands_csv (bool, true).
// The [motion], [display] (and presentation) and [tracker] tables: sim/config/motion_config.h,
// sim/config/display_config.h, sim/config/tracker_config.h.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "sim/config/config.h"
#include "sim/pipeline/experiment.h"

namespace mtp::sim {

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

// Reads every table of `doc` as load_experiment does and checks that no key is unknown, reading no other
// file (no trace, no frame times); with a Schema on `doc` this records every key the readers ask for.
void read_all_tables(config::Document& doc);

}  // namespace mtp::sim
