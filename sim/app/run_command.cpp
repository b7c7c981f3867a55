// run_command.cpp: `mtpsim run CONFIG [-o DIR] [--seed N]`.
//
// The results folder is checked (sim/app/output_paths.h) and its staging folder made before the simulation
// starts, so a run never works for minutes only to find it may not write, and never replaces a folder
// mtpsim did not write. SIGINT or SIGTERM stops a run at its next progress step (a hundred per run): its
// staging folder is removed, it says so and exits 130 or 143 (sim/app/interrupt.h).
#include <chrono>
#include <cstdio>
#include <exception>
#include <iostream>
#include <optional>

#include "sim/app/commands.h"
#include "sim/app/interrupt.h"
#include "sim/app/results.h"
#include "sim/app/results_dir.h"
#include "sim/config/experiment_config.h"
#include "sim/config/scene_config.h"
#include "sim/pipeline/experiment.h"
#include "sim/pipeline/experiment_table.h"

namespace mtp::app {

void add_check_command(CLI::App& app, int& exit_code) {
  auto config = std::make_shared<std::string>();
  CLI::App* check =
      app.add_subcommand("check", "Validate an experiment file and every file it reads, without running it");
  check->add_option("config", *config, "Experiment file (TOML)")->required();
  check->callback([config, &exit_code] {
    try {
      const sim::ExperimentSpec spec = sim::load_experiment(*config);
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

void add_run_command(CLI::App& app, int& exit_code) {
  struct Options {
    std::string config;
    std::string out_dir;
    std::optional<std::string> seed;
    bool quiet = false;
    bool allow_empty = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* run = app.add_subcommand("run", "Run an experiment from a TOML file and write its results");
  run->add_option("config", opt->config, "Experiment file (TOML)")->required();
  run->add_option("-o,--output", opt->out_dir, "Results directory (default: results/<experiment name>)");
  run->add_option("--seed", opt->seed, "Override the experiment's seed (decimal, 0 to 2^63-1)");
  run->add_flag("-q,--quiet", opt->quiet, "Print nothing on success");
  run->add_flag("--allow-empty", opt->allow_empty,
                "Write results even when no refresh was measured (their statistics are then null)");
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
      sim::ExperimentSpec spec = sim::load_experiment(opt->config, seed);
      const std::filesystem::path dir = opt->out_dir.empty() ? std::filesystem::path("results") / spec.name
                                                             : std::filesystem::path(opt->out_dir);
      sim::throw_if_interrupted();
      sim::ResultsDir out(dir, spec.inputs);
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
      const sim::ExperimentResult result = sim::run_into(spec, out);
      if (result.measured == 0 && !opt->allow_empty) {
        std::cerr << "mtpsim: error: " << spec.name
                  << ": nothing was measured: " << sim::why_nothing_measured(spec, result)
                  << "; no results written (--allow-empty writes them, with null statistics)\n";
        exit_code = 1;
        return;
      }
      if (shown) std::fprintf(stderr, "mtpsim: %s: writing results\n", spec.name.c_str());
      sim::finish_results(spec, result, out);
      const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!opt->quiet) {
        std::cout << sim::result_table(spec, result);
        std::cout << "  results: " << dir.string() << "/ (summary.json"
                  << (spec.frames_csv ? ", frames.csv" : "") << (spec.rows_csv ? ", rows.csv" : "")
                  << (spec.bands_csv ? ", bands.csv" : "") << ")\n"
                  << std::flush;
      }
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
