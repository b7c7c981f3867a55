// python_plot.h: a plot drawn by a script in scripts/ under the first Python that imports matplotlib.
// Models: the interpreters tried in order (an override, /usr/bin/python3 where install-deps puts
// matplotlib, python3 on PATH) and one line on stderr saying which drew the plot, or why none could.
// Ignores: the plot's content (the script's); a plot is never a result (the CSV has the numbers).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace mtp::sim {

// An interpreter to try for the plot: the command that runs it, and how messages name it.
struct Python {
  std::string command, shown;
  bool is_override = false;
};

// The interpreters to try, in order: the override (`option`, else $MTPSIM_PYTHON), the system's
// /usr/bin/python3, then python3 on PATH (a virtual environment's, say).
std::vector<Python> python_candidates(const std::string& option);

// Draws `png` from `csv` with scripts/<script_name> (CSV PNG TITLE) and the first of `pythons` that
// imports matplotlib, saying which on stderr as "mtpsim: <command>: ..."; false (with the reason in one
// line) when it cannot.
bool plot_with_python(const std::string& command, const std::string& script_name,
                      const std::filesystem::path& csv, const std::filesystem::path& png,
                      const std::string& title, const std::vector<Python>& pythons);

}  // namespace mtp::sim
