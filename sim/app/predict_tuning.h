// predict_tuning.h: the search `mtpsim predict` runs for a tuned key (KEY=tuned), per horizon.
// Models: the key's grid first (sim/app/predictor_spec.cpp; the first lowest wins); where the lowest is at
// the grid's end, steps on past it on the key's scale (ln x, or ln(x / (1 − x)) for keys in (0, 1)), one
// last grid step at a time, until the objective rises again (the optimum is bracketed) or the search's
// limit is reached, then narrows the bracket by golden-section search (Kiefer 1953) on that scale. An
// optimum at a limit (or a grid end of 0, the key's "off") is said, since the best may lie beyond.
// Ignores: several minima (the grid's resolution decides which one is bracketed).
// Source: docs/models.md, "Tuning beyond the grid".
#pragma once

#include <functional>
#include <string>

#include "sim/app/predictor_spec.h"

namespace mtp::sim {

struct TunedValue {
  double value = 0;
  double objective = 0;  // the objective at value
  std::string at_bound;  // "" or which limit it ended at ("the search's upper limit 0.9999")
  bool beyond_grid = false;
  int evaluations = 0;
};

// The value of `t`'s key minimising `objective` (per-report RMS over the fit set, or any function).
TunedValue tune(const Tuning& t, const std::function<double(double)>& objective);

}  // namespace mtp::sim
