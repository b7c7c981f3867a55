// plot_command.cpp: `mtpsim plot RESULTS_DIR [--python PY]` (sim/app/plot_results.h).
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <system_error>

#include <nlohmann/json.hpp>

#include "sim/app/commands.h"
#include "sim/app/output_paths.h"
#include "sim/app/plot_python.h"
#include "sim/app/plot_results.h"

namespace mtp::app {

namespace fs = std::filesystem;

namespace {

// A staging folder removed with everything in it when the scope ends (mtpsim made it and all it holds).
struct Staging {
  fs::path path;
  ~Staging() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// summary.json with `added` in its manifest, before summary.json itself (which stays last).
std::string with_files(const fs::path& summary, const std::vector<std::string>& added) {
  std::ifstream in(summary, std::ios::binary);
  nlohmann::json j = nlohmann::json::parse(in);
  std::vector<std::string> files;
  for (const auto& f : j["files"])
    if (f != "summary.json") files.push_back(f.get<std::string>());
  for (const std::string& a : added)
    if (std::find(files.begin(), files.end(), a) == files.end()) files.push_back(a);
  files.push_back("summary.json");
  j["files"] = files;
  return j.dump(2) + "\n";
}

}  // namespace

PlotOutcome plot_results(const fs::path& dir, const std::string& python) {
  const sim::ResultsFolderCheck check = sim::inspect_results_folder(dir);
  if (!check.exists) throw sim::OutputError("'" + dir.string() + "': no such results folder");
  if (!check.mtpsim_results) throw sim::OutputError("'" + dir.string() + "' " + check.problem);
  const fs::path script = scripts_dir() / "plot_results.py";
  if (!fs::exists(script)) throw std::runtime_error(script.string() + " not found (set MTPSIM_SCRIPTS_DIR)");
  const PythonChoice choice = python_with_matplotlib(python_candidates(python));
  if (!choice.python)
    throw std::runtime_error("no plot: none of " + choice.tried +
                             " imports matplotlib (install python3-matplotlib; --python or MTPSIM_PYTHON "
                             "names another)");
  const fs::path abs = fs::absolute(dir).lexically_normal();
  const fs::path final_dir = abs.filename().empty() ? abs.parent_path() : abs;
  Staging staging{final_dir.parent_path() /
                  ("." + final_dir.filename().string() + ".plot-" + std::to_string(::getpid()))};
  std::error_code ec;
  fs::remove_all(staging.path, ec);
  if (!fs::create_directory(staging.path, ec) || ec)
    throw sim::OutputError("'" + dir.string() + "': cannot write beside it (" + staging.path.string() + ")");
  const std::string cmd = shell_quoted(choice.python->command) + " " + shell_quoted(script.string()) + " " +
                          shell_quoted(final_dir.string()) + " " + shell_quoted(staging.path.string()) +
                          " >/dev/null";
  if (std::system(cmd.c_str()) != 0)
    throw std::runtime_error("no plot: " + script.filename().string() + " failed under " +
                             choice.python->shown);
  std::vector<std::string> added;
  for (const auto& e : fs::directory_iterator(staging.path)) added.push_back(e.path().filename().string());
  std::sort(added.begin(), added.end());
  // The manifest first, so that the folder never holds a file its summary.json does not list.
  const fs::path summary_tmp = staging.path / "summary.json";
  {
    std::ofstream out(summary_tmp, std::ios::binary);
    out << with_files(final_dir / "summary.json", added);
    if (!out) throw std::runtime_error("cannot write '" + (final_dir / "summary.json").string() + "'");
  }
  fs::rename(summary_tmp, final_dir / "summary.json");
  for (const std::string& name : added) fs::rename(staging.path / name, final_dir / name);
  return {added, choice.python->shown + (choice.passed_over.empty()
                                             ? std::string()
                                             : " (" + choice.passed_over + " cannot import matplotlib)")};
}

std::string plot_message(const std::string& who, const PlotOutcome& p) {
  const std::size_t n = p.files.size() / 2;
  return "mtpsim: " + who + ": " + std::to_string(n) + (n == 1 ? " plot" : " plots") + " drawn with " +
         p.drawn_with;
}

void plot_after(const fs::path& dir, const std::string& python, bool quiet, const std::string& who) {
  try {
    const PlotOutcome p = plot_results(dir, python);
    if (!quiet) std::cerr << plot_message(who, p) << "\n";
  } catch (const std::exception& e) {
    std::cerr << "mtpsim: " << who << ": " << e.what() << "\n";
  }
}

void add_plot_command(CLI::App& app, int& exit_code) {
  struct Options {
    std::string dir, python;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "plot",
      "Draw a results folder's plots (PNG, each with its series as CSV) and add them to its manifest");
  cmd->add_option("results", opt->dir, "A results folder that mtpsim run or mtpsim predict wrote")
      ->required();
  cmd->add_option(
      "--python", opt->python,
      "The Python that draws (default: $MTPSIM_PYTHON; then /usr/bin/python3, then python3 on PATH: "
      "the first that imports matplotlib)");
  cmd->callback([opt, &exit_code] {
    try {
      const PlotOutcome p = plot_results(opt->dir, opt->python);
      const std::vector<std::string>& files = p.files;
      std::cerr << plot_message("plot", p) << "\n";
      std::cout << "  plots: " << opt->dir << "/ (";
      for (std::size_t i = 0; i < files.size(); ++i) std::cout << (i ? ", " : "") << files[i];
      std::cout << ")\n";
      exit_code = 0;
    } catch (const std::exception& e) {
      std::cerr << "mtpsim: error: " << e.what() << "\n";
      exit_code = 1;
    }
  });
}

}  // namespace mtp::app
