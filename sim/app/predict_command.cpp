// predict_command.cpp: `mtpsim predict TRACE... --format F [--whole] [--horizons ...] [--predictors ...]
// [--ppd N] [--display-hz N] [--set KEY=VALUE ...] [-o DIR]`, or `--train FILES --test FILES` in place of
// the traces: ranks the predictors on recorded motions (sim/app/predict_eval.h says what is measured and
// how; several files are pooled as sim/app/predict_pool.h says).
//
// The trace is read as an experiment's [motion] kind = "trace" reads it (sim/config/motion_config.h
// load_trace); --set passes further [motion] keys (TOML values: --set 'device="T20"' --set end_s=30).
// Results go to a ResultsDir (predict.csv, predict_timing.csv (the wall-clock cost, apart so the others
// are byte-identical run to run), summary.json, and predict_rms.png where a Python with
// matplotlib draws it via scripts/plot_predict.py: --python, else $MTPSIM_PYTHON, then /usr/bin/python3,
// then python3 on PATH, the first that imports matplotlib; it says which, or that none did, and succeeds).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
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
#include "sim/app/predict_pool.h"
#include "sim/app/results_dir.h"
#include "sim/config/motion_config.h"
#include "tracking/traces/trace_formats.h"

namespace mtp::app {

namespace {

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
  std::vector<std::string> traces, train, test;
  bool whole = false;
  sim::BootstrapOptions bootstrap;
  std::string format, out_dir, python;
  bool plot = false;  // --plot: mtpsim plot's plots as well, once committed
  std::vector<double> horizons{5, 10, 20, 30, 50, 75, 100};
  std::vector<std::string> predictors = sim::default_predictor_specs();
  std::vector<std::string> keys;
  double ppd = 15, display_hz = 90, jitter_cutoff_hz = sim::PredictOptions{}.jitter_cutoff_hz;
  CLI::Option *horizons_option = nullptr, *ppd_option = nullptr, *display_hz_option = nullptr,
              *cutoff_option = nullptr;
};

void add_options(CLI::App& cmd, PredictArgs& a) {
  cmd.add_option("traces", a.traces,
                 "The trace files (euroc: or mav0 folders); several are pooled, each tuned on its first half "
                 "and scored on its second (one value per tuned key over them all), unless --whole");
  cmd.add_option("--train", a.train,
                 "Instead of traces: tune on these whole files (comma-separated), score on --test's")
      ->delimiter(',')
      ->allow_extra_args(false);
  cmd.add_option("--test", a.test, "With --train: the files scored, whole (none of them in --train)")
      ->delimiter(',')
      ->allow_extra_args(false);
  cmd.add_flag("--whole", a.whole,
               "No split: tune and score over whole recordings (to compare with other tools)");
  cmd.add_option(
         "--bootstrap-resamples", a.bootstrap.resamples,
         "Several files: resamples of the bootstrap over files for the gain's interval, in [1, 1000000]")
      ->capture_default_str();
  cmd.add_option("--bootstrap-seed", a.bootstrap.seed, "Several files: the bootstrap's seed")
      ->capture_default_str();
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
                 "A further [motion] key as motion.KEY=VALUE, VALUE as TOML writes it, as run's --set: --set "
                 "'motion.device=\"T20\"' --set motion.end_s=30 (repeatable; KEY=VALUE alone, without "
                 "motion., is the same)")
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
  const auto refuse_files = [](const std::string& why) {
    std::cerr << "mtpsim: error: " << why << "\n";
    return std::nullopt;
  };
  if (a.train.empty() != a.test.empty())
    return refuse_files(std::string(a.train.empty() ? "--test" : "--train") + " needs " +
                        (a.train.empty() ? "--train" : "--test"));
  if (!a.train.empty() && !a.traces.empty())
    return refuse_files("give trace files or --train and --test, not both");
  if (!a.train.empty() && a.whole)
    return refuse_files("--whole applies to trace files, not --train and --test");
  if (a.train.empty() && a.traces.empty()) return refuse_files("no trace file (or --train and --test) given");
  if (a.bootstrap.resamples < 1 || a.bootstrap.resamples > 1'000'000)
    return refuse_files("--bootstrap-resamples '" + std::to_string(a.bootstrap.resamples) +
                        "': must be in [1, 1000000]");
  for (const auto* list : {&a.traces, &a.train, &a.test})
    for (std::size_t i = 0; i < list->size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (std::filesystem::path((*list)[i]).lexically_normal() ==
            std::filesystem::path((*list)[j]).lexically_normal())
          return refuse_files((*list)[i] + " is given twice");
  for (const std::string& t : a.train)
    for (const std::string& u : a.test)
      if (std::filesystem::weakly_canonical(t) == std::filesystem::weakly_canonical(u))
        return refuse_files(t +
                            " is given to both --train and --test: a file scored must not be one the "
                            "tuning saw");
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
  s["trace"] = a.traces.front();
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
    if (!row.parameter.empty() && row.timing == "per_report") {
      nlohmann::json t = {
          {"predictor", row.predictor}, {"horizon_ms", row.horizon_ms}, {"parameter", row.parameter}};
      if (!row.at_bound.empty()) t["at_bound"] = row.at_bound;
      tuned.push_back(t);
    }
  s["tuned"] = tuned;
  s["ranking"] = ranking;
  return s;
}

// One recording, loaded: its truth (outliving the motion that points at it), IMU, report and motion.
struct Loaded {
  std::filesystem::path path;
  std::unique_ptr<tracking::PoseHistory> truth;
  std::shared_ptr<const tracking::RecordedImu> imu;
  nlohmann::json report;
  sim::PredictMotion motion;
};

std::unique_ptr<Loaded> load(const std::string& file, const PredictArgs& a, bool any_gyro) {
  auto l = std::make_unique<Loaded>();
  l->path = file;
  l->truth = sim::load_trace(l->path, a.format, a.keys, "mtpsim predict", &l->report, &l->imu);
  l->motion = sim::trace_motion(*l->truth, l->path.filename().string() + " (" + a.format + ")", l->imu.get(),
                                any_gyro);
  return l;
}

// Writes the plot and summary.json, commits the folder and says where it is.
void finish(sim::ResultsDir& out, const std::filesystem::path& dir, std::vector<std::string> files,
            const std::string& plot_csv, const std::string& title, const PredictArgs& a,
            const std::function<nlohmann::json(const std::vector<std::string>&)>& summary) {
  const std::filesystem::path png = out.staged("predict_rms.png");
  if (plot_with_python("predict", "plot_predict.py", out.staged(plot_csv), png, title,
                       python_candidates(a.python)))
    files.push_back("predict_rms.png");
  files.push_back("summary.json");
  out.write("summary.json", summary(files).dump(2) + "\n");
  out.commit();
  std::cout << "  results: " << dir.string() << "/ (";
  for (std::size_t i = 0; i < files.size(); ++i) std::cout << (i ? ", " : "") << files[i];
  std::cout << ")\n" << std::flush;
  if (a.plot) plot_after(dir, a.python, false, "predict");
}

// One trace file: its table, ranking and folder, as they have always been.
void predict_one(const PredictArgs& a, const sim::PredictOptions& po, bool any_gyro) {
  const std::filesystem::path trace_path(a.traces.front());
  const std::filesystem::path dir =
      a.out_dir.empty() ? std::filesystem::path("results") / ("predict-" + trace_path.stem().string())
                        : std::filesystem::path(a.out_dir);
  sim::ResultsDir out(dir, {trace_path});
  const auto l = load(a.traces.front(), a, any_gyro);
  const sim::PredictMotion& m = l->motion;
  sim::throw_if_interrupted();
  const sim::PredictResult r =
      sim::evaluate_pool({&m}, {&m}, a.whole ? sim::PredictSplit::whole : sim::PredictSplit::half, po)
          .files.front();
  sim::throw_if_interrupted();
  const std::string ranking = sim::predict_ranking(r);
  std::cout << sim::predict_table(m, r) << "ranking by RMS:\n" << ranking;
  out.write("predict.csv", sim::predict_csv(r));
  out.write("predict_timing.csv", sim::predict_timing_csv(r));
  finish(out, dir, {"predict.csv", "predict_timing.csv"}, "predict.csv", m.name, a,
         [&](const std::vector<std::string>& files) {
           return predict_summary(a, po, m, r, l->report, files, ranking);
         });
}

// The pooled rows as a result predict_ranking reads (rms only).
sim::PredictResult as_result(const std::vector<sim::PooledRow>& rows) {
  sim::PredictResult r;
  for (const sim::PooledRow& p : rows) {
    sim::PredictRow row;
    row.predictor = p.predictor;
    row.horizon_ms = p.horizon_ms;
    row.timing = p.timing;
    row.rms_deg = p.rms_deg;
    row.parameter = p.parameter;
    r.rows.push_back(row);
  }
  return r;
}

nlohmann::json pooled_summary(const PredictArgs& a, const sim::PredictOptions& po,
                              const std::vector<std::unique_ptr<Loaded>>& fit,
                              const std::vector<std::unique_ptr<Loaded>>& score, const sim::PoolResult& pool,
                              const std::vector<sim::PooledRow>& rows, const std::vector<std::string>& files,
                              const std::string& ranking) {
  nlohmann::json s;
  s["program"] = "mtpsim";
  s["version"] = MTPSIM_VERSION;
  s["command"] = "predict";
  s["files"] = files;
  s["format"] = a.format;
  s["split"] = !a.train.empty() ? "train_test" : a.whole ? "whole" : "half";
  const auto list = [](const std::vector<std::unique_ptr<Loaded>>& ls) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& l : ls)
      j.push_back(
          {{"trace", l->path.string()}, {"reports", l->motion.reports.size()}, {"motion", l->report}});
    return j;
  };
  if (!a.train.empty()) s["train"] = list(fit);
  s["scored"] = list(score);
  nlohmann::json splits = nlohmann::json::array();
  for (const sim::PredictResult& r : pool.files) splits.push_back(r.split_text);
  s["scored_splits"] = splits;
  s["ppd"] = po.ppd;
  s["display_hz"] = po.display_hz;
  s["jitter_cutoff_hz"] = po.jitter_cutoff_hz;
  s["bootstrap"] = {{"resamples", a.bootstrap.resamples},
                    {"seed", a.bootstrap.seed},
                    {"interval", "95%, percentile, files drawn with replacement"}};
  nlohmann::json preds = nlohmann::json::object();
  for (const std::string& n : po.predictors) preds[n] = sim::parse_predictor_spec(n).label;
  s["predictors"] = preds;
  nlohmann::json tuned = nlohmann::json::array();
  for (const sim::PooledRow& row : rows)
    if (!row.parameter.empty() && row.timing == "per_report") {
      nlohmann::json t = {
          {"predictor", row.predictor}, {"horizon_ms", row.horizon_ms}, {"parameter", row.parameter}};
      if (!row.at_bound.empty()) t["at_bound"] = row.at_bound;
      tuned.push_back(t);
    }
  s["tuned"] = tuned;
  s["ranking"] = ranking;
  s["definitions"] = {
      {"predict.csv", "each scored file's rows, as a single file's predict.csv with the file first"},
      {"predict_pooled.csv",
       "every scored file together, each weighted by its predictions: rms, jitter and hf_jitter the root of "
       "the weighted mean square, max the largest; gain_vs_cv = 1 - rms / rms of "
       "constant_velocity:rate=reports, its 95% interval from the bootstrap over files"}};
  return s;
}

// Several files, or --train and --test: a table per scored file, the pooled table, and the folder.
void predict_pooled(const PredictArgs& a, const sim::PredictOptions& po, bool any_gyro) {
  const bool split_files = !a.train.empty();
  const std::vector<std::string>& scored = split_files ? a.test : a.traces;
  const std::filesystem::path dir = a.out_dir.empty() ? std::filesystem::path("results") / "predict-pooled"
                                                      : std::filesystem::path(a.out_dir);
  std::vector<std::filesystem::path> inputs;
  for (const auto* list : {&a.train, &scored})
    for (const std::string& f : *list) inputs.emplace_back(f);
  sim::ResultsDir out(dir, inputs);
  std::vector<std::unique_ptr<Loaded>> fit, score;
  for (const std::string& f : a.train) fit.push_back(load(f, a, any_gyro));
  for (const std::string& f : scored) score.push_back(load(f, a, any_gyro));
  std::vector<const sim::PredictMotion*> fit_m, score_m;
  for (const auto& l : fit) fit_m.push_back(&l->motion);
  for (const auto& l : score) score_m.push_back(&l->motion);
  sim::throw_if_interrupted();
  const sim::PredictSplit split = split_files ? sim::PredictSplit::train_test
                                  : a.whole   ? sim::PredictSplit::whole
                                              : sim::PredictSplit::half;
  const sim::PoolResult pool = sim::evaluate_pool(split_files ? fit_m : score_m, score_m, split, po);
  sim::throw_if_interrupted();
  const std::vector<sim::PooledRow> rows = sim::pool_rows(pool, a.bootstrap);
  const std::string ranking = sim::predict_ranking(as_result(rows));
  std::vector<std::string> names;
  std::string timing = "file,predictor,horizon_ms,ns_per_prediction\n";
  for (std::size_t i = 0; i < score.size(); ++i) {
    std::cout << sim::predict_table(score[i]->motion, pool.files[i]) << "\n";
    names.push_back(score[i]->path.filename().string());
    const std::string t = sim::predict_timing_csv(pool.files[i]);
    for (std::size_t b = t.find('\n') + 1; b < t.size();) {
      const std::size_t e = t.find('\n', b);
      timing += names.back() + "," + t.substr(b, e - b + 1);
      b = e + 1;
    }
  }
  if (split_files) {
    std::cout << "tuned on " << fit.size() << " training file" << (fit.size() == 1 ? "" : "s") << ":";
    for (const auto& l : fit) std::cout << " " << l->path.filename().string();
    std::cout << "\n";
  }
  std::cout << sim::pooled_table(rows, score.size(), a.bootstrap) << "ranking by pooled RMS:\n" << ranking;
  out.write("predict.csv", sim::predict_files_csv(pool, names));
  out.write("predict_pooled.csv", sim::pooled_csv(rows));
  out.write("predict_timing.csv", timing);
  finish(out, dir, {"predict.csv", "predict_pooled.csv", "predict_timing.csv"}, "predict_pooled.csv",
         "pooled over " + std::to_string(score.size()) + " files", a,
         [&](const std::vector<std::string>& files) {
           return pooled_summary(a, po, fit, score, pool, rows, files, ranking);
         });
}

// Reads the traces, ranks the predictors, prints the tables and writes the results folder.
void predict(const PredictArgs& a, const sim::PredictOptions& po) {
  bool any_gyro = false;
  for (const std::string& n : po.predictors) any_gyro = any_gyro || sim::parse_predictor_spec(n).uses_gyro;
  if (a.traces.size() == 1)
    predict_one(a, po, any_gyro);
  else
    predict_pooled(a, po, any_gyro);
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
