// experiment_config.h: an experiment from its TOML file, read, checked and turned into a run's stages.
// Models: [experiment], [app], [render_cost], [predictor], [compositor] warp and [metrics] read here;
// [motion], [display] (and presentation) and [tracker] in motion_config.h, display_config.h and
// tracker_config.h. [metrics] takes either pixels_per_degree (a symmetric FOV over the eye's resolution)
// or all four fov_*_deg angles (the left eye's XrFovf; the right eye mirrors it). Defaults are the config
// structs'; every key, with its type, range, condition and meaning: `mtpsim keys` (key_table.h).
// Ignores: files the tables name until load_experiment reads them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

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

// What the command line changes in the file: a point of its [sweep] (sweep_config.h), then each
// `--set table.key=VALUE` in order (config::Document::set).
struct Overrides {
  std::optional<std::size_t> sweep_point;
  std::vector<std::string> sets;
};

// Parses and validates the file completely (unknown keys included) before any work; throws
// config::ConfigError naming file, line and key (or "--set table.key" for an override's value).
ExperimentSpec load_experiment(const std::filesystem::path& file,
                               std::optional<std::uint64_t> seed_override = {},
                               const Overrides& overrides = {});
// The document of `file` with `overrides` applied, not yet read.
std::unique_ptr<config::Document> load_document(const std::filesystem::path& file,
                                                const Overrides& overrides);
// The same from a document's text, read as if it were the file `as_file` (relative paths resolve against
// its folder; messages name it).
ExperimentSpec load_experiment_text(std::string_view text, const std::filesystem::path& as_file,
                                    std::optional<std::uint64_t> seed_override = {});
ExperimentSpec load_experiment_document(std::unique_ptr<config::Document> doc,
                                        const std::filesystem::path& file,
                                        std::optional<std::uint64_t> seed_override = {});

// Reads every table of `doc` as load_experiment does and checks that no key is unknown, reading no other
// file (no trace, no frame times); with a Schema on `doc` this records every key the readers ask for.
void read_all_tables(config::Document& doc);

}  // namespace mtp::sim
