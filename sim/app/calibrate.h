// calibrate.h: a base experiment's unknown keys fitted to a runtime's own latency log (mtpsim calibrate).
// Models: a log of the three spans a runtime logs per vsync (ILLIXR's mtp CSV: imu_to_display,
// predict_to_display, render_to_display, wall_time, in ms; other column names by flag), checked; the
// distance between its distributions and a run's (quantile loss: the RMS over the three spans and the
// 19 quantiles 5 %..95 % of their difference, ms); a deterministic coordinate search over the keys'
// ranges. Ignores: the log's order beyond wall_time's check (distributions only); warm-up (trim the log).
// Source: docs/models.md, "Calibrating against a runtime's log".
#pragma once

#include <array>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace mtp::sim {

// The log's column names: the three spans, then the wall time (ms).
struct LogColumns {
  std::array<std::string, 3> spans = {"imu_to_display", "predict_to_display", "render_to_display"};
  std::string wall_time = "wall_time";
};
inline constexpr std::size_t kMinLogRows = 100;

// The spans per row (ms), in LogColumns::spans' order.
struct RuntimeLog {
  std::filesystem::path file;
  std::array<std::vector<double>, 3> spans;
};
// Throws std::runtime_error naming the file, and the line (and column) where there is one: a missing
// column, a cell that is not a finite number, wall_time going back, fewer than kMinLogRows rows.
RuntimeLog read_runtime_log(const std::filesystem::path& file, const LogColumns& columns);

// The quantile levels the distance compares: 0.05, 0.10, ..., 0.95.
std::vector<double> distance_levels();
// The type-7 q-quantile of `v` (sorted here on a copy).
double quantile_of(std::vector<double> v, double q);
// The quantile loss: sqrt(mean over the spans and levels of (Q_a(q) - Q_b(q))^2), ms.
double quantile_distance(const std::array<std::vector<double>, 3>& a,
                         const std::array<std::vector<double>, 3>& b);

// A key to fit and its range, from "table.key=LO:HI".
struct FitKey {
  std::string key;
  double lo = 0, hi = 0;
};
// Throws std::invalid_argument naming the spec for a malformed one (no '=', no ':', not numbers, lo >= hi).
FitKey parse_fit_key(const std::string& spec);

struct FitResult {
  std::vector<double> values;  // per key
  double distance = 0;
  int evaluations = 0;
};
// Coordinate search from the ranges' midpoints: each key in turn tried a step up and down (the step a
// quarter of its range at first, halved when no move helps, 8 halvings), moves kept when they lower
// `distance`; deterministic for a deterministic `distance`.
FitResult coordinate_search(const std::vector<FitKey>& keys,
                            const std::function<double(const std::vector<double>&)>& distance);

}  // namespace mtp::sim
