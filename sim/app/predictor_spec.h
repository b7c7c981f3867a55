// predictor_spec.h: a predictor as `mtpsim predict --predictors` names it, KIND[:KEY=VALUE]...
// Models: the [predictor] table of that kind with those keys, read by the same factory as a run's
// (tracking/predictor_registry.h); one key may be `tuned`, searched over its grid, stated here; the
// default list (the predictors the README ranks) and their legends.
// Ignores: how the predictors are scored (sim/app/predict_eval.h).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "tracking/predictor.h"
#include "tracking/predictor_registry.h"

namespace mtp::sim {

// How the search steps beyond the grid: log, in ln x (x > 0); log_odds, in ln(x / (1 − x)) (x in (0, 1)).
enum class TuningScale { log, log_odds };

// The key of a kind that `mtpsim predict` can tune (KEY=tuned), the values it tries first, and how far
// the search may go past the grid's ends (sim/app/predict_tuning.h): [lower, upper], inside the key's range.
struct Tuning {
  tracking::PredictorKind kind;
  std::string_view key;
  std::string_view shown;  // how the tuned column names it ("alpha=0.4")
  std::vector<double> grid;
  TuningScale scale = TuningScale::log;
  double lower = 0, upper = 0;  // the search's limits (a grid value of 0 is the key's "off", never passed)
};

struct PredictorSpec {
  std::string name;   // as written: the rows' predictor
  std::string label;  // what it means, for the legend
  tracking::PredictorKind kind = tracking::PredictorKind::none;
  std::string table;               // the [predictor] table it stands for: kind and the keys it sets
  const Tuning* tuning = nullptr;  // the key it tunes, or nullptr
  bool uses_gyro = false;          // fed the gyro where a report has one
  // A fresh factory, the tuned key (if any) set to `value`.
  tracking::PredictorFactory make(double value = 0) const;
};

// Throws std::invalid_argument naming the spec (and the key) for an unknown kind, a setting that is not
// KEY=VALUE, a key given twice, a key the kind does not take, a value the key does not take, or `tuned`
// on a key that is not the kind's tuned one.
PredictorSpec parse_predictor_spec(const std::string& spec);

// The predictors `mtpsim predict` ranks by default, in order.
const std::vector<std::string>& default_predictor_specs();

}  // namespace mtp::sim
