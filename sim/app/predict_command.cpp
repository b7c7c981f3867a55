// predict_command.cpp: `mtpsim predict TRACE --format F [--horizons ...] [--predictors ...] [--ppd N]
// [--display-hz N] [--set KEY=VALUE ...] [-o DIR]`: ranks the predictors on a recorded motion
// (sim/app/predict_eval.h says what is measured and how).
//
// The trace is read as an experiment's [motion] kind = "trace" reads it (sim/config/motion_config.h
// load_trace); --set passes further [motion] keys (TOML values: --set 'device="T20"' --set end_s=30).
// Results go to a ResultsDir (predict.csv, predict_timing.csv (the wall-clock cost, apart so the others
// are byte-identical run to run), summary.json, and predict_rms.png where a Python with
// matplotlib draws it via scripts/plot_predict.py: --python, else $MTPSIM_PYTHON, then /usr/bin/python3,
// then python3 on PATH, the first that imports matplotlib; it says which, or that none did, and succeeds).
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/app/commands.h"
#include "sim/app/interrupt.h"
#include "sim/app/plot_python.h"
#include "sim/app/plot_results.h"
#include "sim/app/predict_eval.h"
#include "sim/app/predict_output.h"
#include "sim/app/results_dir.h"
#include "sim/config/motion_config.h"
#include "tracking/traces/trace_formats.h"

namespace mtp::app {

namespace {

// Draws the plot with scripts/plot_predict.py and the first of `pythons` that imports matplotlib, saying
// which; false (with the reason in one line on stderr) when it cannot.
bool plot(const std::filesystem::path& csv, const std::filesystem::path& png, const std::string& title,
          const std::vector<Python>& pythons) {
  const std::filesystem::path script = scripts_dir() / "plot_predict.py";
  if (!std::filesystem::exists(script)) {
    std::cerr << "mtpsim: predict: no plot: " << script.string() << " not found (set MTPSIM_SCRIPTS_DIR)\n";
    return false;
  }
  const PythonChoice choice = python_with_matplotlib(pythons);
  if (!choice.python) {
    std::cerr << "mtpsim: predict: no plot: none of " << choice.tried
              << " imports matplotlib (the CSV has the numbers; --python or MTPSIM_PYTHON names another)\n";
    return false;
  }
  const Python& py = *choice.python;
  const std::string cmd = shell_quoted(py.command) + " " + shell_quoted(script.string()) + " " +
                          shell_quoted(csv.string()) + " " + shell_quoted(png.string()) + " " +
                          shell_quoted(title);
  if (std::system(cmd.c_str()) != 0 || !std::filesystem::exists(png)) {
    std::cerr << "mtpsim: predict: no plot: " << script.filename().string() << " failed under " << py.shown
              << "\n";
    return false;
  }
  std::cerr << "mtpsim: predict: plot drawn with " << py.shown
            << (choice.passed_over.empty() ? std::string()
                                           : " (" + choice.passed_over + " cannot import matplotlib)")
            << "\n";
  return true;
}

std::string shortest(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// The `i`th value of `o` as the user typed it, or `v` when it was not given.
std::string typed(const CLI::Option* o, std::size_t i, double v) {
  return i < o->results().size() ? o->results()[i] : shortest(v);
}

// The command line, as parsed; the options kept to name a value as typed.
struct PredictArgs {
  std::string trace, format, out_dir, python;
  bool plot = false;  // --plot: mtpsim plot's plots as well, once committed
  std::vector<double> horizons{5, 10, 20, 30, 50, 75, 100};
  std::vector<std::string> predictors = sim::default_predictor_specs();
  std::vector<std::string> keys;
  double ppd = 15, display_hz = 90, jitter_cutoff_hz = sim::PredictOptions{}.jitter_cutoff_hz;
  CLI::Option *horizons_option = nullptr, *ppd_option = nullptr, *display_hz_option = nullptr,
              *cutoff_option = nullptr;
};

void add_options(CLI::App& cmd, PredictArgs& a) {
  cmd.add_option("trace", a.trace, "The trace file (euroc: or its mav0 folder)")->required();
  cmd.add_option("--format", a.format, "The trace's format, as [motion] format")
      ->required()
      ->check(CLI::IsMember(tracking::trace_format_choices()));
  a.horizons_option = cmd.add_option("--horizons", a.horizons,
                                     "Prediction horizons in ms, each in (0, 10000], comma-separated")
                          ->delimiter(',')
                          ->allow_extra_args(false);
  cmd.add_option(
         "--predictors", a.predictors,
         "Predictors, comma-separated, each KIND[:KEY=VALUE]...: a [predictor] kind and its keys "
         "(constant_velocity:rate=gyro, kalman:use_gyro=false); KEY=tuned searches the kind's tuned key "
         "(alpha, theta, accel_noise_deg_s2, adaptive_speed_deg_s) per horizon (default: the README's ten)")
      ->delimiter(',')
      ->allow_extra_args(false);
  a.ppd_option =
      cmd.add_option("--ppd", a.ppd, "Display pixels per degree, in (0, 10000], for errors in pixels");
  a.display_hz_option = cmd.add_option("--display-hz", a.display_hz,
                                       "Display refresh rate of the display timing, in (0, 100000]");
  a.cutoff_option =
      cmd.add_option("--jitter-cutoff-hz", a.jitter_cutoff_hz,
                     "hf_jitter_deg counts the error's power above this frequency (display timing), in [0, "
                     "display-hz / 2)")
          ->capture_default_str();
  cmd.add_option("--set", a.keys,
                 "A further [motion] key as KEY=VALUE, VALUE as TOML writes it: --set 'device=\"T20\"' "
                 "--set end_s=30 --set generic.header=false (repeatable)")
      ->allow_extra_args(false);
  cmd.add_option("-o,--output", a.out_dir, "Results directory (default: results/predict-<trace name>)");
  cmd.add_option(
      "--python", a.python,
      "The Python that draws the plot (default: $MTPSIM_PYTHON; then /usr/bin/python3, then python3 "
      "on PATH: the first that imports matplotlib)");
  cmd.add_flag("--plot", a.plot,
               "Then draw the results' plots, as mtpsim plot does (the error relative to constant velocity)");
}

// The arguments as PredictOptions, or nullopt after saying on stderr which one is wrong and why (each
// number out of its range named as typed: CLI11 keeps the strings).
std::optional<sim::PredictOptions> checked_options(const PredictArgs& a) {
  sim::PredictOptions po;
  po.horizons_ms = a.horizons;
  po.predictors = a.predictors;
  po.ppd = a.ppd;
  po.display_hz = a.display_hz;
  po.jitter_cutoff_hz = a.jitter_cutoff_hz;
  for (const std::string& n : po.predictors) {
    try {
      sim::parse_predictor_spec(n);
    } catch (const std::invalid_argument& e) {
      std::cerr << "mtpsim: error: --predictors: " << e.what() << "\n";
      return std::nullopt;
    }
  }
  const auto refuse = [&](const CLI::Option* o, std::size_t i, double v, const std::string& range) {
    std::cerr << "mtpsim: error: " << o->get_name() << " '" << typed(o, i, v) << "': must be in " << range
              << "\n";
    return std::nullopt;
  };
  for (std::size_t i = 0; i < po.horizons_ms.size(); ++i)
    if (const double h = po.horizons_ms[i]; !(h > 0 && h <= 10'000))
      return refuse(a.horizons_option, i, h, "(0, 10000] ms (each horizon)");
  if (!(po.ppd > 0 && po.ppd <= 10'000))
    return refuse(a.ppd_option, 0, po.ppd, "(0, 10000] pixels per degree");
  if (!(po.display_hz > 0 && po.display_hz <= 100'000))
    return refuse(a.display_hz_option, 0, po.display_hz, "(0, 100000] Hz");
  if (!(po.jitter_cutoff_hz >= 0 && po.jitter_cutoff_hz < po.display_hz / 2))
    return refuse(a.cutoff_option, 0, po.jitter_cutoff_hz,
                  "[0, " + shortest(po.display_hz / 2) + ") Hz (half the display rate)");
  return po;
}

// summary.json: what was run on what, the split, the tuned values, and what each column means.
nlohmann::json predict_summary(const PredictArgs& a, const sim::PredictOptions& po,
                               const sim::PredictMotion& m, const sim::PredictResult& r,
                               const nlohmann::json& motion_report, const std::vector<std::string>& files,
                               const std::string& ranking) {
  nlohmann::json s;
  s["program"] = "mtpsim";
  s["version"] = MTPSIM_VERSION;
  s["command"] = "predict";
  s["files"] = files;
  s["trace"] = a.trace;
  s["format"] = a.format;
  s["motion"] = motion_report;
  s["reports"] = m.reports.size();
  s["split"] = r.split_text;
  s["split_s"] = (r.split - m.begin).seconds();
  s["ppd"] = po.ppd;
  s["display_hz"] = po.display_hz;
  s["jitter_cutoff_hz"] = po.jitter_cutoff_hz;
  if (!m.gyro_source.empty()) s["gyro_source"] = m.gyro_source;
  s["definitions"] = {
      {"error", "angle of log(q_pred * q_true^-1), degrees; truth is the trace interpolated by PoseHistory"},
      {"per_report", "at each report's time t (that report observed), predict t + h"},
      {"display",
       "at display frames t_f = t0 + k/display_hz (reports with time <= t_f observed), predict t_f + h"},
      {"jitter_deg",
       "RMS of |e_k - e_(k-1)| over consecutive instants (display frames; per_report: reports), e "
       "the error rotation vector in degrees"},
      {"hf_jitter_deg",
       "display timing: RMS of the error's part above jitter_cutoff_hz, degrees: Welch's method "
       "over the display frames (256-frame Hann segments overlapping by half, each mean "
       "removed; power above the cut-off summed over the error's three components); empty "
       "for per_report"},
      {"ns_per_prediction",
       "in predict_timing.csv (wall-clock, so it differs run to run; the other files do not): wall "
       "time of observing every report and predicting once after each, per prediction, fastest of 3 "
       "passes, same process as none"}};
  nlohmann::json preds = nlohmann::json::object();
  for (const std::string& n : po.predictors) preds[n] = sim::parse_predictor_spec(n).label;
  s["predictors"] = preds;
  nlohmann::json tuned = nlohmann::json::array();
  for (const sim::PredictRow& row : r.rows)
    if (!row.parameter.empty() && row.timing == "per_report")
      tuned.push_back(
          {{"predictor", row.predictor}, {"horizon_ms", row.horizon_ms}, {"parameter", row.parameter}});
  s["tuned"] = tuned;
  s["ranking"] = ranking;
  return s;
}

// Reads the trace, ranks the predictors, prints the table and writes the results folder.
void predict(const PredictArgs& a, const sim::PredictOptions& po) {
  const std::filesystem::path trace_path(a.trace);
  const std::filesystem::path dir =
      a.out_dir.empty() ? std::filesystem::path("results") / ("predict-" + trace_path.stem().string())
                        : std::filesystem::path(a.out_dir);
  sim::ResultsDir out(dir, {trace_path});
  nlohmann::json motion_report;
  std::shared_ptr<const tracking::RecordedImu> imu;
  const auto truth = sim::load_trace(trace_path, a.format, a.keys, "mtpsim predict", &motion_report, &imu);
  bool any_gyro = false;
  for (const std::string& n : po.predictors) any_gyro = any_gyro || sim::parse_predictor_spec(n).uses_gyro;
  const sim::PredictMotion m =
      sim::trace_motion(*truth, trace_path.filename().string() + " (" + a.format + ")", imu.get(), any_gyro);

  sim::throw_if_interrupted();
  const sim::PredictResult r = sim::evaluate_predictors(m, po);
  sim::throw_if_interrupted();
  const std::string ranking = sim::predict_ranking(r);
  std::cout << sim::predict_table(m, r) << "ranking by RMS:\n" << ranking;

  out.write("predict.csv", sim::predict_csv(r));
  out.write("predict_timing.csv", sim::predict_timing_csv(r));
  std::vector<std::string> files = {"predict.csv", "predict_timing.csv"};
  const std::filesystem::path png = out.staged("predict_rms.png");
  if (plot(out.staged("predict.csv"), png, m.name, python_candidates(a.python)))
    files.push_back("predict_rms.png");
  files.push_back("summary.json");
  out.write("summary.json", predict_summary(a, po, m, r, motion_report, files, ranking).dump(2) + "\n");
  out.commit();
  std::cout << "  results: " << dir.string() << "/ (";
  for (std::size_t i = 0; i < files.size(); ++i) std::cout << (i ? ", " : "") << files[i];
  std::cout << ")\n" << std::flush;
  if (a.plot) plot_after(dir, a.python, false, "predict");
}

}  // namespace

void add_predict_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<PredictArgs>();
  CLI::App* cmd = app.add_subcommand(
      "predict", "Rank head-pose predictors on a recorded trace: angular error against horizon, two timings");
  add_options(*cmd, *args);
  cmd->callback([args, &exit_code] {
    const sim::InterruptGuard interrupts;  // polled between the steps and at the commit
    try {
      const std::optional<sim::PredictOptions> po = checked_options(*args);
      if (!po) {
        exit_code = 2;
        return;
      }
      predict(*args, *po);
      exit_code = 0;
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
