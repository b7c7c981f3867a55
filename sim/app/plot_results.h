// plot_results.h: `mtpsim plot RESULTS_DIR`, and `--plot` on run and predict: a results folder's plots.
// Models: scripts/plot_results.py, under the Python plot_python.h finds, drawing into a staging folder
// beside the results (".NAME.plot-PID"); then summary.json is rewritten listing the new files (written
// first, and renamed into place, so the folder stays one mtpsim wrote whatever happens), and the files are
// renamed in, replacing only earlier plots the manifest lists. A folder mtpsim did not write is refused.
// Ignores: a run replacing the folder at the same moment (a plot takes no lock).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace mtp::app {

struct PlotOutcome {
  std::vector<std::string> files;  // the PNGs and their CSVs, sorted
  std::string drawn_with;          // which Python drew them, and any override passed over
};
// Draws the plots of `dir` with the Python `python` names (empty: the default order). Throws
// sim::OutputError when `dir` is not a results folder mtpsim wrote, std::runtime_error when no Python
// imports matplotlib or the script fails (the folder then as it was).
PlotOutcome plot_results(const std::filesystem::path& dir, const std::string& python);
// The one line saying so ("mtpsim: WHO: N plots drawn with PY"), for stderr.
std::string plot_message(const std::string& who, const PlotOutcome& p);
// --plot on run and predict: plot_results once the folder is committed, saying so (unless `quiet`); a
// failure to draw is said in one line on stderr, and the command's results and exit status stand.
void plot_after(const std::filesystem::path& dir, const std::string& python, bool quiet,
                const std::string& who);

}  // namespace mtp::app
