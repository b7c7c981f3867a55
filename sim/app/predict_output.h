// predict_output.h: `mtpsim predict`'s results as text.
// Models: the rows of sim/app/predict_eval.h (which says what the numbers are) as the table, predict.csv,
// predict_timing.csv and the ranking lines.
// Tuned values that ended at a limit of their search are listed under the table.
// Ignores: the plot (scripts/plot_predict.py draws it from predict.csv) and summary.json (the command's).
#pragma once

#include <string>

#include "sim/app/predict_eval.h"
#include "sim/app/predict_pool.h"

namespace mtp::sim {

// The results as a table (fixed-width text), as CSV (the columns: predictor, horizon_ms, timing, rms_deg,
// p95_deg, p99_deg, max_deg, rms_px, jitter_deg, hf_jitter_deg: deterministic), the measured cost as CSV of
// its own (predictor, horizon_ms, ns_per_prediction: wall-clock, differs run to run), and the ranking lines:
// which predictor ranks first by RMS at 20 and 50 ms in each timing and how it compares with constant
// velocity.
// The ranking's constant velocity: the rate from the reports.
inline constexpr const char* kRankingBaseline = "constant_velocity:rate=reports";

std::string predict_table(const PredictMotion& motion, const PredictResult& r);
std::string predict_csv(const PredictResult& r);
std::string predict_timing_csv(const PredictResult& r);
std::string predict_ranking(const PredictResult& r);

// Several files: predict.csv with the file first (file, then predict_csv's columns), and the pooled rows
// (sim/app/predict_pool.h) as a table and as predict_pooled.csv (predictor, horizon_ms, timing,
// predictions, rms_deg, max_deg, jitter_deg, hf_jitter_deg, gain_vs_cv, gain_ci_low, gain_ci_high; the
// gains as fractions).
std::string predict_files_csv(const PoolResult& pool, const std::vector<std::string>& names);
std::string pooled_table(const std::vector<PooledRow>& rows, std::size_t files, const BootstrapOptions& b);
std::string pooled_csv(const std::vector<PooledRow>& rows);

}  // namespace mtp::sim
