// config_edit.h: an experiment's TOML text with some numbers set, for searches over a config's keys.
// Models: each dotted key ("tracker.imu.latency_ms") set to a number in the parsed document, its tables
// made where absent, and the document written back as TOML (toml++'s writer). Ignores: the comments and
// layout of the input (the output is toml++'s); whether the key is one a reader asks for (loading the
// result says so, located).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace mtp::config {

// `text` (read as `file_name` in messages) with every (dotted key, value) set; throws ConfigError for a
// syntax error, or a key whose parent is not a table.
std::string with_numbers(std::string_view text, const std::filesystem::path& file_name,
                         const std::vector<std::pair<std::string, double>>& values);

}  // namespace mtp::config
