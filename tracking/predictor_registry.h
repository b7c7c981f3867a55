// predictor_registry.h: every head-pose predictor by kind.
// Models: a kind's name, one line of meaning, the keys its table takes and the factory that reads them
// (sim/core/parameters.h), as pbrt-v4's Create(parameters); an experiment's [predictor] table and
// `mtpsim predict --predictors` both read predictors here.
// A new predictor: its file in tracking/ (the class and its read_* factory), its kind in the enum below
// and one entry in predictor_registry.cpp. Ignores: how a run or predict uses the predictor.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sim/core/parameters.h"
#include "tracking/predictor.h"

namespace mtp::tracking {

enum class PredictorKind {
  none,
  constant_velocity,
  constant_acceleration,
  double_exponential,
  alpha_beta_gamma,
  kalman,
  adaptive_linear,
  mlp,
  imm
};

struct PredictorEntry {
  PredictorKind kind;
  std::string_view name;                   // the table's kind = "..."
  std::string_view meaning;                // one line
  std::span<const std::string_view> keys;  // the keys its table takes besides kind, as `create` reads them
  PredictorSetup (*create)(const Parameters& table);
};

// Every predictor, in the enum's order.
std::span<const PredictorEntry> predictor_entries();
const PredictorEntry& predictor_entry(PredictorKind kind);
// Throws std::invalid_argument for an unknown name, naming the known ones.
const PredictorEntry& predictor_entry(std::string_view name);
std::string to_string(PredictorKind kind);

// A table of settings read as a predictor: its kind ("none" when absent), then that kind's keys; a key of
// another kind is an error naming the kinds it applies to.
struct ChosenPredictor {
  PredictorKind kind = PredictorKind::none;
  PredictorSetup setup;
};
ChosenPredictor read_predictor(const Parameters& table);

}  // namespace mtp::tracking
