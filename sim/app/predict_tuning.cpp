#include "sim/app/predict_tuning.h"

#include <cmath>
#include <limits>

#include "sim/core/format.h"

namespace mtp::sim {

namespace {

double to_scale(TuningScale s, double x) {
  return s == TuningScale::log ? std::log(x) : std::log(x / (1 - x));
}

double from_scale(TuningScale s, double u) {
  return s == TuningScale::log ? std::exp(u) : 1 / (1 + std::exp(-u));
}

// The objective, counting evaluations and keeping the lowest seen.
struct Search {
  const std::function<double(double)>& f;
  TunedValue best;
  double eval(double x) {
    const double e = f(x);
    ++best.evaluations;
    if (e < best.objective) {
      best.objective = e;
      best.value = x;
    }
    return e;
  }
};

// Golden-section search for the minimum of f(from_scale(u)) in [a, b] (which brackets it), 16 steps: the
// bracket shrinks to 0.618^16 ≈ 0.0005 of its width.
void golden(Search& s, TuningScale scale, double a, double b) {
  const double r = (std::sqrt(5.0) - 1) / 2;
  double c = b - r * (b - a), d = a + r * (b - a);
  double fc = s.eval(from_scale(scale, c)), fd = s.eval(from_scale(scale, d));
  for (int i = 0; i < 16; ++i) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - r * (b - a);
      fc = s.eval(from_scale(scale, c));
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + r * (b - a);
      fd = s.eval(from_scale(scale, d));
    }
  }
}

}  // namespace

TunedValue tune(const Tuning& t, const std::function<double(double)>& objective) {
  Search s{objective, {}};
  s.best.objective = std::numeric_limits<double>::infinity();
  std::size_t at = 0;
  for (std::size_t i = 0; i < t.grid.size(); ++i) {
    const double before = s.best.objective;
    s.eval(t.grid[i]);
    if (s.best.objective < before) at = i;
  }
  const std::size_t n = t.grid.size();
  if (n < 2 || (at > 0 && at + 1 < n)) return s.best;  // inside the grid: its value
  const bool up = at + 1 == n;
  const double end = t.grid[at], inner = t.grid[up ? n - 2 : 1];
  if (end <= 0) {  // 0 is the key's "off": nothing lies below it
    s.best.at_bound = "the key's lower limit 0 (off)";
    return s.best;
  }
  const double limit = up ? t.upper : t.lower;
  const double u_limit = to_scale(t.scale, limit);
  const double step = to_scale(t.scale, end) - to_scale(t.scale, inner);  // signed: away from the grid
  double u_prev = to_scale(t.scale, inner), u_best = to_scale(t.scale, end), f_best = s.best.objective;
  for (;;) {
    const bool last = up ? u_best + step >= u_limit : u_best + step <= u_limit;
    const double u_next = last ? u_limit : u_best + step;
    const double f_next = s.eval(last ? limit : from_scale(t.scale, u_next));  // the limit exactly
    if (!(f_next < f_best)) {  // bracketed: [u_prev, u_next] holds the minimum
      s.best.beyond_grid = s.best.value != end || u_prev != to_scale(t.scale, inner);
      golden(s, t.scale, std::min(u_prev, u_next), std::max(u_prev, u_next));
      s.best.beyond_grid = s.best.beyond_grid || s.best.value != end;
      return s.best;
    }
    u_prev = u_best;
    u_best = u_next;
    f_best = f_next;
    s.best.beyond_grid = true;
    if (last) {
      s.best.at_bound =
          std::string("the search's ") + (up ? "upper" : "lower") + " limit " + fmt("%g", limit);
      return s.best;
    }
  }
}

}  // namespace mtp::sim
