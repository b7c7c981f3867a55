// calibrate_command.cpp: `mtpsim calibrate LOG.csv --config BASE.toml --fit KEY=LO:HI ... [-o DIR]`.
//
// Fits the base experiment's keys named by --fit to a runtime's log (sim/app/calibrate.h): every trial is
// the base config with those keys set, run, and its runtime spans compared with the log's by the
// quantile distance. The results folder (fitted.toml, calibration.csv, summary.json, and with --plot
// calibration.png drawn by scripts/plot_calibrate.py where a Python imports matplotlib) follows the
// never-overwrite rule of sim/app/output_paths.h; it is checked before the search starts.
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "sim/app/calibrate.h"
#include "sim/app/commands.h"
#include "sim/app/interrupt.h"
#include "sim/app/plot_python.h"
#include "sim/app/results_dir.h"
#include "sim/config/config_edit.h"
#include "sim/config/experiment_config.h"
#include "sim/core/format.h"
#include "sim/core/input_file.h"
#include "sim/pipeline/experiment.h"

namespace mtp::app {

namespace {

struct CalibrateArgs {
  std::string log, config, out_dir, python;
  bool plot = false;
  std::vector<std::string> fit;
  sim::LogColumns columns;
};

using Spans = std::array<std::vector<double>, 3>;

std::string text_of(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The base config's text with the keys set to `x`.
std::string trial_text(const std::string& base, const CalibrateArgs& a, const std::vector<sim::FitKey>& keys,
                       const std::vector<double>& x) {
  std::vector<std::pair<std::string, double>> values;
  for (std::size_t i = 0; i < keys.size(); ++i) values.emplace_back(keys[i].key, x[i]);
  return config::with_numbers(base, a.config, values);
}

// One run of the base config with the keys set to `x`: its runtime spans per measured refresh.
Spans run_spans(const std::string& text, const CalibrateArgs& a, const std::vector<sim::FitKey>& keys,
                const std::vector<double>& x) {
  sim::ExperimentSpec spec;
  try {
    spec = sim::load_experiment_text(text, a.config);
  } catch (const std::exception& e) {
    std::string set;
    for (std::size_t i = 0; i < keys.size(); ++i)
      set += (i ? ", " : "") + keys[i].key + " = " + fmt("%g", x[i]);
    throw std::runtime_error(std::string(e.what()) + " (with --fit's " + set + ")");
  }
  const sim::ExperimentResult r = sim::run_experiment(spec);
  Spans s;
  for (const sim::DisplayedFrame& f : r.frames) {
    s[0].push_back(f.imu_to_display_ms);
    s[1].push_back(f.predict_to_display_ms);
    s[2].push_back(f.render_to_display_ms);
  }
  if (s[0].empty())
    throw std::runtime_error(a.config + ": the run measured no refresh (with --fit's values)");
  return s;
}

double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

// calibration.csv: per span, the log's and the fitted run's mean, median and p95 (ms).
std::string side_by_side_csv(const sim::LogColumns& c, const Spans& log, const Spans& sim) {
  std::string out = "span,statistic,log_ms,fitted_ms\n";
  for (std::size_t k = 0; k < 3; ++k) {
    out += c.spans[k] + ",mean," + fmt("%.6g", mean_of(log[k])) + "," + fmt("%.6g", mean_of(sim[k])) + "\n";
    out += c.spans[k] + ",p50," + fmt("%.6g", sim::quantile_of(log[k], 0.5)) + "," +
           fmt("%.6g", sim::quantile_of(sim[k], 0.5)) + "\n";
    out += c.spans[k] + ",p95," + fmt("%.6g", sim::quantile_of(log[k], 0.95)) + "," +
           fmt("%.6g", sim::quantile_of(sim[k], 0.95)) + "\n";
    for (const double q : sim::distance_levels())  // the levels the distance compares (q05 .. q95)
      out += c.spans[k] + ",q" + fmt("%02.0f", 100 * q) + "," + fmt("%.6g", sim::quantile_of(log[k], q)) +
             "," + fmt("%.6g", sim::quantile_of(sim[k], q)) + "\n";
  }
  return out;
}

std::string side_by_side_table(const sim::LogColumns& c, const Spans& log, const Spans& sim) {
  std::ostringstream o;
  o << "  span                   log mean / p50 / p95 (ms)     fitted mean / p50 / p95 (ms)\n";
  for (std::size_t k = 0; k < 3; ++k) {
    char line[256];
    std::snprintf(line, sizeof line, "  %-20s %8.3f %8.3f %8.3f      %8.3f %8.3f %8.3f\n", c.spans[k].c_str(),
                  mean_of(log[k]), sim::quantile_of(log[k], 0.5), sim::quantile_of(log[k], 0.95),
                  mean_of(sim[k]), sim::quantile_of(sim[k], 0.5), sim::quantile_of(sim[k], 0.95));
    o << line;
  }
  return o.str();
}

nlohmann::json calibrate_summary(const CalibrateArgs& a, const std::vector<sim::FitKey>& keys,
                                 const sim::FitResult& fit, const std::vector<std::string>& files) {
  nlohmann::json j;
  j["program"] = "mtpsim";
  j["version"] = MTPSIM_VERSION;
  j["command"] = "calibrate";
  j["log"] = a.log;
  j["config"] = a.config;
  nlohmann::json f = nlohmann::json::array();
  for (std::size_t i = 0; i < keys.size(); ++i)
    f.push_back({{"key", keys[i].key}, {"lo", keys[i].lo}, {"hi", keys[i].hi}, {"value", fit.values[i]}});
  j["fitted"] = f;
  j["distance_ms"] = fit.distance;
  j["evaluations"] = fit.evaluations;
  j["definitions"] = {
      {"distance_ms",
       "the quantile loss between the log's and the run's spans: the root mean square, over imu_to_display, "
       "predict_to_display and render_to_display and the 19 levels 5 %, 10 %, ..., 95 %, of the difference "
       "of their type-7 quantiles"},
      {"search",
       "coordinate search from the ranges' midpoints: each key a step up and down (a quarter of its range, "
       "halved 8 times when no move lowers the distance); each trial a run of the base config with the "
       "keys set, at its own seed"}};
  j["files"] = files;
  return j;
}

void calibrate(const CalibrateArgs& a) {
  std::vector<sim::FitKey> keys;
  for (const std::string& s : a.fit) keys.push_back(sim::parse_fit_key(s));
  const sim::RuntimeLog log = sim::read_runtime_log(a.log, a.columns);
  const sim::ExperimentSpec base = sim::load_experiment(a.config);  // the base itself valid, located
  const std::filesystem::path dir =
      a.out_dir.empty()
          ? std::filesystem::path("results") / ("calibrate-" + std::filesystem::path(a.log).stem().string())
          : std::filesystem::path(a.out_dir);
  std::vector<std::filesystem::path> inputs = base.inputs;
  inputs.emplace_back(a.log);
  sim::ResultsDir out(dir, inputs);
  const std::string base_text = text_of(a.config);
  const sim::FitResult fit = sim::coordinate_search(keys, [&](const std::vector<double>& x) {
    sim::throw_if_interrupted();
    return sim::quantile_distance(log.spans, run_spans(trial_text(base_text, a, keys, x), a, keys, x));
  });
  const std::string fitted = trial_text(base_text, a, keys, fit.values);
  const Spans sim_spans = run_spans(fitted, a, keys, fit.values);
  std::cout << "mtpsim calibrate: " << a.config << " fitted to " << a.log << " (" << log.spans[0].size()
            << " rows) in " << fit.evaluations << " runs; quantile distance " << fmt("%.4f", fit.distance)
            << " ms\n";
  for (std::size_t i = 0; i < keys.size(); ++i)
    std::cout << "  " << keys[i].key << " = " << fmt("%.6g", fit.values[i]) << "  (in ["
              << fmt("%g", keys[i].lo) << ", " << fmt("%g", keys[i].hi) << "])\n";
  std::cout << side_by_side_table(a.columns, log.spans, sim_spans);
  std::string header = "# fitted by mtpsim calibrate from " + a.log + " against " + a.config + ":";
  for (std::size_t i = 0; i < keys.size(); ++i)
    header += " " + keys[i].key + " = " + fmt("%.6g", fit.values[i]);
  out.write("fitted.toml", header + "\n" + fitted);
  out.write("calibration.csv", side_by_side_csv(a.columns, log.spans, sim_spans));
  std::vector<std::string> files = {"fitted.toml", "calibration.csv"};
  if (a.plot && plot_with_python("calibrate", "plot_calibrate.py", out.staged("calibration.csv"),
                                 out.staged("calibration.png"), a.log, python_candidates(a.python)))
    files.push_back("calibration.png");
  files.push_back("summary.json");
  out.write("summary.json", calibrate_summary(a, keys, fit, files).dump(2) + "\n");
  out.commit();
  std::cout << "  results: " << dir.string() << "/ (";
  for (std::size_t i = 0; i < files.size(); ++i) std::cout << (i ? ", " : "") << files[i];
  std::cout << ")\n";
}

}  // namespace

void add_calibrate_command(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<CalibrateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Fit a base experiment's unknown keys to a runtime's latency log (ILLIXR's mtp CSV layout)");
  cmd->add_option("log", a->log, "The log: a CSV with a header (ms)")->required();
  cmd->add_option("--config", a->config, "The base experiment (TOML)")->required();
  cmd->add_option("--fit", a->fit,
                  "A key to fit and its range, KEY=LO:HI (repeatable), e.g. app.render_time_ms=1:10")
      ->required();
  cmd->add_option("--imu-column", a->columns.spans[0], "The log's imu_to_display column")
      ->capture_default_str();
  cmd->add_option("--predict-column", a->columns.spans[1], "The log's predict_to_display column")
      ->capture_default_str();
  cmd->add_option("--render-column", a->columns.spans[2], "The log's render_to_display column")
      ->capture_default_str();
  cmd->add_option("--time-column", a->columns.wall_time, "The log's wall time column (must not decrease)")
      ->capture_default_str();
  cmd->add_option("-o,--output", a->out_dir, "Results directory (default: results/calibrate-<log name>)");
  cmd->add_flag("--plot", a->plot,
                "Also draw calibration.png (the quantiles side by side) with scripts/plot_calibrate.py");
  cmd->add_option(
      "--python", a->python,
      "The Python for --plot (default: $MTPSIM_PYTHON, /usr/bin/python3, python3 on PATH: the first "
      "that imports matplotlib)");
  cmd->callback([a, &exit_code] {
    const sim::InterruptGuard interrupts;
    try {
      calibrate(*a);
      exit_code = 0;
    } catch (const std::invalid_argument& e) {
      std::cerr << "mtpsim: error: " << e.what() << "\n";
      exit_code = 2;
    } catch (const sim::Interrupted& e) {
      std::cerr << "mtpsim: " << e.what() << "; no results written\n";
      exit_code = e.exit_code();
    } catch (const std::exception& e) {
      std::cerr << "mtpsim: error: " << e.what() << "\n";
      exit_code = 1;
    }
  });
}

}  // namespace mtp::app
