// run_command.cpp: `mtpsim run CONFIG [-o DIR] [--seed N] [--timeline FILE.json [--timeline-window S,E]]`.
//
// The results folder is checked (sim/app/output_paths.h) and its staging folder made before the simulation
// starts (and the timeline's file, sim/app/timeline_file.h), so a run never works for minutes only to find it
// may not write, and never replaces a folder mtpsim did not write. SIGINT or SIGTERM stops a run at its next
// progress step (a hundred per run): its staging folder is removed, it says so and exits 130 or 143
// (sim/app/interrupt.h).
#include <chrono>
#include <cstdio>
#include <exception>
#include <iostream>
#include <optional>
#include <stdexcept>

#include "sim/app/commands.h"
#include "sim/app/interrupt.h"
#include "sim/app/plot_results.h"
#include "sim/app/results.h"
#include "sim/app/results_dir.h"
#include "sim/app/timeline_file.h"
#include "sim/config/experiment_config.h"
#include "sim/config/scene_config.h"
#include "sim/pipeline/experiment.h"
#include "sim/pipeline/experiment_table.h"

namespace mtp::app {

void add_set_option(CLI::App& cmd, std::vector<std::string>& sets) {
  cmd.add_option("--set", sets,
                 "Set a key as table.key=VALUE, VALUE as TOML writes it (--set display.refresh_hz=120 --set "
                 "'present.mode=\"mailbox\"'), checked like the file's; a relative path resolves from the "
                 "working directory (repeatable)")
      ->allow_extra_args(false);
}

void add_check_command(CLI::App& app, int& exit_code) {
  auto config = std::make_shared<std::string>();
  auto overrides = std::make_shared<sim::Overrides>();
  CLI::App* check =
      app.add_subcommand("check", "Validate an experiment file and every file it reads, without running it");
  check->add_option("config", *config, "Experiment file (TOML)")->required();
  add_set_option(*check, overrides->sets);
  check->callback([config, overrides, &exit_code] {
    try {
      const sim::ExperimentSpec spec = sim::load_experiment(*config, {}, *overrides);
      std::cout << *config << ": ok: experiment '" << spec.name << "', " << spec.duration.seconds()
                << " s; motion: " << spec.motion.report.value("source", std::string("?"));
      if (spec.scene) std::cout << "; scene: " << sim::describe_scene(*spec.scene);
      std::cout << "\n";
      exit_code = 0;
    } catch (const std::exception& e) {
      std::cerr << "mtpsim: error: " << e.what() << "\n";
      exit_code = 1;
    }
  });
}

namespace {

struct RunOptions {
  std::string config;
  std::string out_dir;
  std::optional<std::string> seed;
  bool quiet = false;
  bool allow_empty = false;
  std::string timeline, timeline_window;
  bool plot = false;
  sim::Overrides overrides;
};

// --timeline-window, read before the config: false after saying why on stderr (a usage error).
bool read_window(const RunOptions& opt, std::optional<sim::TimelineWindow>& window) {
  if (opt.timeline_window.empty()) return true;
  std::string why;
  window = sim::parse_timeline_window(opt.timeline_window, why);
  if (window && !opt.timeline.empty()) return true;
  std::cerr << "mtpsim: error: --timeline-window '" << opt.timeline_window
            << "': " << (window ? "needs --timeline FILE" : why) << "\n";
  return false;
}

// --timeline: its file checked and opened before the run (sim/app/timeline_file.h), and the run's target.
void open_timeline(const RunOptions& opt, const std::optional<sim::TimelineWindow>& window,
                   const sim::ExperimentSpec& spec, const std::filesystem::path& dir,
                   std::optional<sim::TimelineFile>& file, std::optional<sim::TimelineTarget>& target) {
  if (opt.timeline.empty()) return;
  target.emplace();
  if (window) target->window = *window;
  if (target->window.begin >= TimePoint::origin() + spec.duration) {
    char end[32];
    std::snprintf(end, sizeof end, "%g", spec.duration.seconds());
    throw std::runtime_error("--timeline-window '" + opt.timeline_window +
                             "': starts at or after the run's end (" + end + " s)");
  }
  file.emplace(opt.timeline, spec.inputs, dir);
  target->out = &file->stream();
}

}  // namespace

void add_run_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<RunOptions>();
  CLI::App* run = app.add_subcommand("run", "Run an experiment from a TOML file and write its results");
  run->add_option("config", opt->config, "Experiment file (TOML)")->required();
  run->add_option("-o,--output", opt->out_dir, "Results directory (default: results/<experiment name>)");
  run->add_option("--seed", opt->seed, "Override the experiment's seed (decimal, 0 to 2^63-1)");
  run->add_flag("-q,--quiet", opt->quiet, "Print nothing on success");
  add_set_option(*run, opt->overrides.sets);
  // mtpsim sweep runs each point as `mtpsim run CONFIG --sweep-point N` (sim/app/sweep_command.cpp).
  run->add_option("--sweep-point", opt->overrides.sweep_point,
                  "Run point N of the file's [sweep] (as mtpsim sweep does)")
      ->group("");
  run->add_flag("--allow-empty", opt->allow_empty,
                "Write results even when no refresh was measured (their statistics are then null)");
  run->add_option(
      "--timeline", opt->timeline,
      "Write the run's events as Chrome trace-event JSON (Perfetto, chrome://tracing) to a new file");
  run->add_option("--timeline-window", opt->timeline_window,
                  "Only the events starting in START,END simulated seconds (default: the whole run)");
  run->add_flag(
      "--plot", opt->plot,
      "Then draw the results' plots, as mtpsim plot does (a Python without matplotlib: said, not an error)");
  run->callback([opt, &exit_code] {
    const sim::InterruptGuard interrupts;
    bool line_open = false;  // a progress line without its newline is on stderr
    try {
      const auto t0 = std::chrono::steady_clock::now();
      std::optional<std::uint64_t> seed;
      if (opt->seed) {
        const auto parsed = sim::parse_seed(*opt->seed);
        if (!parsed) {
          std::cerr << "mtpsim: error: --seed '" << *opt->seed << "': " << sim::seed_range_text() << "\n";
          exit_code = 2;
          return;
        }
        seed = *parsed;
      }
      std::optional<sim::TimelineWindow> window;
      if (!read_window(*opt, window)) {
        exit_code = 2;
        return;
      }
      sim::ExperimentSpec spec = sim::load_experiment(opt->config, seed, opt->overrides);
      const std::filesystem::path dir = opt->out_dir.empty() ? std::filesystem::path("results") / spec.name
                                                             : std::filesystem::path(opt->out_dir);
      sim::throw_if_interrupted();
      sim::ResultsDir out(dir, spec.inputs);
      std::optional<sim::TimelineFile> timeline_file;
      std::optional<sim::TimelineTarget> timeline;
      open_timeline(*opt, window, spec, dir, timeline_file, timeline);
      if (spec.stages.record_live) spec.stages.record_live(out.staged(sim::StageFactory::live_capture));
      // Each progress step polls for SIGINT and SIGTERM. Progress on stderr once a run has taken more than
      // a second, at most twice a second; none with -q, which prints nothing on success.
      auto last = t0;
      bool shown = false;
      spec.progress = [&](const char* stage, double done) {
        sim::throw_if_interrupted();
        if (opt->quiet) return;
        const auto now = std::chrono::steady_clock::now();
        if (now - t0 < std::chrono::seconds(1) || (now - last < std::chrono::milliseconds(500) && done < 1.0))
          return;
        last = now;
        shown = true;
        line_open = done < 1.0;
        std::fprintf(stderr, "\rmtpsim: %s: %s %3.0f%%", spec.name.c_str(), stage, 100.0 * done);
        if (done >= 1.0) std::fprintf(stderr, "\n");
      };
      const sim::ExperimentResult result = sim::run_into(spec, out, timeline ? &*timeline : nullptr);
      if (result.measured == 0 && !opt->allow_empty) {
        std::cerr << "mtpsim: error: " << spec.name
                  << ": nothing was measured: " << sim::why_nothing_measured(spec, result)
                  << "; no results written (--allow-empty writes them, with null statistics)\n";
        exit_code = 1;
        return;
      }
      if (shown) std::fprintf(stderr, "mtpsim: %s: writing results\n", spec.name.c_str());
      sim::finish_results(spec, result, out);
      if (timeline_file) timeline_file->publish();
      const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!opt->quiet) {
        std::cout << sim::result_table(spec, result);
        std::cout << "  results: " << dir.string() << "/ (summary.json"
                  << (spec.frames_csv ? ", frames.csv" : "") << (spec.rows_csv ? ", rows.csv" : "")
                  << (spec.bands_csv ? ", bands.csv" : "") << ")\n";
        if (timeline_file) std::cout << "  timeline: " << timeline_file->path().string() << "\n";
        std::cout << std::flush;
      }
      if (opt->plot) plot_after(dir, "", opt->quiet, "run");
      if (!opt->quiet)
        std::fprintf(stderr, "mtpsim: %s: %.3f s simulated in %.3f s wall, %llu events\n", spec.name.c_str(),
                     spec.duration.seconds(), wall_s, static_cast<unsigned long long>(result.events));
      exit_code = 0;
    } catch (const sim::Interrupted& e) {
      std::cerr << (line_open ? "\n" : "") << "mtpsim: " << e.what() << "; no results written\n";
      exit_code = e.exit_code();
    } catch (const std::exception& e) {
      std::cerr << "mtpsim: error: " << e.what() << "\n";
      exit_code = 1;
    }
  });
}

}  // namespace mtp::app
