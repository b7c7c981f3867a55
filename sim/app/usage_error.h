// usage_error.h: CLI11's parse errors (unknown subcommand or option, missing argument, bad value) as
// mtpsim's usage errors: `mtpsim: error: ...` with the nearest subcommand or option suggested, exit 2.
// Models: the nearest word by optimal-string-alignment distance (insert, delete, substitute, swap two
// neighbours: each 1), suggested when at most max(1, longer length / 3) edits away and fewer than the
// shorter's length (options compared without their dashes: `-x` is not near `-h`).
// Ignores: keys of experiment files (their errors come from sim/config), help and --version (exit 0).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace mtp::app {

// The exit code of a usage error.
inline constexpr int kUsageExit = 2;

// Optimal-string-alignment edit distance between `a` and `b`.
int edit_distance(const std::string& a, const std::string& b);
// The candidate nearest `word` (the first of equals), when close enough; nullopt otherwise.
std::optional<std::string> nearest_word(const std::string& word, const std::vector<std::string>& candidates);

// Prints `e` on stderr as a usage error of `app` (which `e` came from parsing), suggesting the nearest
// subcommand or option; returns 2. Help and --version print as CLI11 does and return 0.
int report_parse_error(const CLI::App& app, const CLI::ParseError& e);

}  // namespace mtp::app
