#include "tracking/predictor_registry.h"

#include <algorithm>
#include <stdexcept>

#include "sim/core/stage_registry.h"

#include "tracking/adaptive_linear_predictor.h"
#include "tracking/extrapolating_predictor.h"
#include "tracking/imm_predictor.h"
#include "tracking/kalman_predictor.h"
#include "tracking/mlp_predictor.h"
#include "tracking/smoothing_predictors.h"

namespace mtp::tracking {

namespace {

PredictorSetup read_none(const Parameters&) {
  return {[] { return std::make_unique<HoldPredictor>(); }};
}

// One entry per kind, in the enum's order.
const PredictorEntry kEntries[] = {
    {PredictorKind::none, "none", "the newest report, held", {}, read_none},
    {PredictorKind::constant_velocity, "constant_velocity", "constant angular velocity, extrapolated",
     kExtrapolatingKeys,
     [](const Parameters& t) { return read_extrapolating(t, ExtrapolationModel::constant_velocity); }},
    {PredictorKind::constant_acceleration, "constant_acceleration",
     "constant angular acceleration, extrapolated", kExtrapolatingKeys,
     [](const Parameters& t) { return read_extrapolating(t, ExtrapolationModel::constant_acceleration); }},
    {PredictorKind::double_exponential, "double_exponential", "double exponential smoothing (LaViola 2003)",
     kDoubleExponentialKeys, read_double_exponential},
    {PredictorKind::alpha_beta_gamma, "alpha_beta_gamma",
     "alpha-beta-gamma tracker (a constant-acceleration Kalman filter)", kAlphaBetaGammaKeys,
     read_alpha_beta_gamma},
    {PredictorKind::kalman, "kalman", "error-state Kalman filter on SO(3)", kKalmanKeys, read_kalman},
    {PredictorKind::adaptive_linear, "adaptive_linear",
     "the rate predicted by a linear filter fitted as the head moves (RLS with forgetting)",
     kAdaptiveLinearKeys, read_adaptive_linear},
    {PredictorKind::mlp, "mlp",
     "constant velocity corrected by a small MLP over the recent rates, fitted on the training recordings",
     kMlpKeys, read_mlp},
    {PredictorKind::imm, "imm",
     "interacting multiple models: still, constant velocity and constant acceleration Kalman filters, "
     "Markov-switched (Blom & Bar-Shalom 1988)",
     kImmKeys, read_imm},
};

// The [predictor] kind key's meaning.
constexpr std::string_view kKindDoc =
    "none: the newest tracker report, held; constant_velocity, constant_acceleration: extrapolated "
    "(tracking/extrapolating_predictor.h); double_exponential (LaViola 2003), alpha_beta_gamma: "
    "smoothed (tracking/smoothing_predictors.h); kalman: an error-state Kalman filter on SO(3) "
    "(tracking/kalman_predictor.h); adaptive_linear: the rate predicted by recursive least squares on "
    "the recent rates (tracking/adaptive_linear_predictor.h); mlp: constant velocity corrected by a small "
    "learned network over the recent rates (tracking/mlp_predictor.h); imm: interacting multiple models, "
    "still, constant velocity and constant acceleration Kalman filters mixed by a Markov chain "
    "(tracking/imm_predictor.h)";

// The kinds `key` applies to, as the error for another kind names them: "\"a\" or \"b\"", or "a
// predicting kind" for every kind but none.
std::string takers(std::string_view key) {
  const auto n =
      std::ranges::count_if(kEntries, [&](const PredictorEntry& e) { return entry_takes(e, key); });
  if (n + 1 == std::ssize(kEntries) && !entry_takes(predictor_entry(PredictorKind::none), key))
    return "a predicting kind";
  return entry_takers(std::span<const PredictorEntry>(kEntries), key);
}

// Every key of every kind, in the order the entries first take them.
std::vector<std::string_view> every_key() {
  std::vector<std::string_view> keys;
  for (const PredictorEntry& e : kEntries)
    for (const std::string_view k : e.keys)
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
  return keys;
}

}  // namespace

std::span<const PredictorEntry> predictor_entries() {
  return kEntries;
}

const PredictorEntry& predictor_entry(PredictorKind kind) {
  return entry_of(predictor_entries(), kind);
}

const PredictorEntry& predictor_entry(std::string_view name) {
  return entry_named(predictor_entries(), name, "predictor kind");
}

std::string to_string(PredictorKind kind) {
  return std::string(predictor_entry(kind).name);
}

ChosenPredictor read_predictor(const Parameters& t) {
  const PredictorEntry& e =
      predictor_entry(t.get_choice("kind", "none", entry_names(predictor_entries()), kKindDoc));
  for (const std::string_view key : every_key())
    if (t.has(key) && !entry_takes(e, key)) t.fail(key, "applies only with kind = " + takers(key));
  if (e.keys.empty()) return {e.kind, e.create(t)};
  const auto when = t.applies_when(entry_condition(predictor_entries(), e, "kind"));
  return {e.kind, e.create(t)};
}

}  // namespace mtp::tracking
