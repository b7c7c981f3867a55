// plot_python.h: which Python draws mtpsim's plots, and where its scripts are.
// Models: the interpreters tried in order: an override (--python, else $MTPSIM_PYTHON), the system's
// /usr/bin/python3 (where install-deps puts python3-matplotlib), then python3 on PATH; the first that
// imports matplotlib draws. Scripts: $MTPSIM_SCRIPTS_DIR, else share/mtpsim/scripts beside the binary's
// folder (an installed mtpsim), else the source tree's scripts/.
// Ignores: versions of matplotlib (any that imports draws).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace mtp::app {

std::string shell_quoted(const std::string& s);  // 's' for sh, quotes escaped
std::filesystem::path scripts_dir();

// An interpreter to try: the command that runs it, and how messages name it.
struct Python {
  std::string command, shown;
  bool is_override = false;
};
std::vector<Python> python_candidates(const std::string& option);

// The first of `pythons` that imports matplotlib; `tried` lists every one asked, `passed_over` the
// override that could not import it (empty if none).
struct PythonChoice {
  std::optional<Python> python;
  std::string tried, passed_over;
};
PythonChoice python_with_matplotlib(const std::vector<Python>& pythons);

// Draws `png` from `csv` with scripts/<script_name> (CSV PNG TITLE) under the first of `pythons` that
// imports matplotlib, saying which on stderr as "mtpsim: <command>: ..."; false (with the reason in one
// line) when it cannot. A plot is never a result: the CSV has the numbers.
bool plot_with_python(const std::string& command, const std::string& script_name,
                      const std::filesystem::path& csv, const std::filesystem::path& png,
                      const std::string& title, const std::vector<Python>& pythons);

}  // namespace mtp::app
