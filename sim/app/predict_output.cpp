#include "sim/app/predict_output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "sim/core/format.h"
#include "sim/metrics/error_spectrum.h"

namespace mtp::sim {

std::string predict_table(const PredictMotion& m, const PredictResult& r) {
  std::ostringstream s;
  s << m.name << ": " << m.reports.size() << " reports over " << fmt("%.3f", (m.end - m.begin).seconds())
    << " s\n  split: " << r.split_text << "\n";
  if (!m.gyro_source.empty())
    s << "  gyro-fed predictors (rate=gyro or auto; kalman unless use_gyro=false): " << m.gyro_source << "\n";
  int width = 27;  // the predictor column: its longest name
  for (const PredictRow& row : r.rows) width = std::max(width, static_cast<int>(row.predictor.size()));
  char line[512];
  std::snprintf(line, sizeof line, "  %-*s %6s %-10s %8s %8s %8s %8s %8s %9s %9s %8s  %s\n", width,
                "predictor", "h ms", "timing", "rms deg", "p95 deg", "p99 deg", "max deg", "rms px", "jitter",
                "hf jitter", "ns/pred", "tuned");
  s << line;
  for (const PredictRow& row : r.rows) {
    const std::string hf = std::isnan(row.hf_jitter_deg) ? "-" : fmt("%.4f", row.hf_jitter_deg);
    std::snprintf(line, sizeof line, "  %-*s %6g %-10s %8.3f %8.3f %8.3f %8.3f %8.2f %9.4f %9s %8.1f  %s\n",
                  width, row.predictor.c_str(), row.horizon_ms, row.timing.c_str(), row.rms_deg, row.p95_deg,
                  row.p99_deg, row.max_deg, row.rms_px, row.jitter_deg, hf.c_str(), row.ns_per_prediction,
                  row.parameter.c_str());
    s << line;
  }
  for (const PredictRow& row : r.rows)
    if (!row.at_bound.empty() && row.timing == "per_report")
      s << "  tuned at a limit: " << row.predictor << " at " << fmt("%g", row.horizon_ms)
        << " ms: " << row.parameter << " is " << row.at_bound << "; the optimum may lie beyond\n";
  s << "  jitter: RMS of |e_k - e_(k-1)| over consecutive display frames (per_report: consecutive reports), "
       "e the "
       "error rotation vector in degrees\n"
       "  hf jitter: RMS of the error's part above "
    << fmt("%g", r.jitter_cutoff_hz) << " Hz at display frames (Welch: " << metrics::kWelchSegment
    << "-frame Hann segments, half overlapping, the three components' power added), degrees\n";
  return s.str();
}

namespace {

void csv_rows(std::ostringstream& s, const PredictResult& r, const std::string& file) {
  for (const PredictRow& row : r.rows)
    s << file << row.predictor << ',' << fmt("%g", row.horizon_ms) << ',' << row.timing << ','
      << fmt("%.6g", row.rms_deg) << ',' << fmt("%.6g", row.p95_deg) << ',' << fmt("%.6g", row.p99_deg) << ','
      << fmt("%.6g", row.max_deg) << ',' << fmt("%.6g", row.rms_px) << ',' << fmt("%.6g", row.jitter_deg)
      << ',' << (std::isnan(row.hf_jitter_deg) ? std::string() : fmt("%.6g", row.hf_jitter_deg)) << '\n';
}

constexpr const char* kCsvColumns =
    "predictor,horizon_ms,timing,rms_deg,p95_deg,p99_deg,max_deg,rms_px,jitter_deg,hf_jitter_deg\n";

std::string blank_nan(double v, const char* f = "%.6g") {
  return std::isnan(v) ? std::string() : fmt(f, v);
}

}  // namespace

std::string predict_csv(const PredictResult& r) {
  std::ostringstream s;
  s << kCsvColumns;
  csv_rows(s, r, "");
  return s.str();
}

std::string predict_files_csv(const PoolResult& pool, const std::vector<std::string>& names) {
  std::ostringstream s;
  s << "file," << kCsvColumns;
  for (std::size_t i = 0; i < pool.files.size(); ++i) csv_rows(s, pool.files[i], names[i] + ",");
  return s.str();
}

std::string pooled_table(const std::vector<PooledRow>& rows, std::size_t files, const BootstrapOptions& b) {
  std::ostringstream s;
  s << "pooled over " << files << " file" << (files == 1 ? "" : "s")
    << " (each weighted by its predictions; gain = 1 - rms / rms of " << kRankingBaseline
    << ", 95% interval by bootstrap over files: " << b.resamples << " resamples, seed " << b.seed << ")\n";
  int width = 27;
  for (const PooledRow& row : rows) width = std::max(width, static_cast<int>(row.predictor.size()));
  char line[512];
  std::snprintf(line, sizeof line, "  %-*s %6s %-10s %8s %8s %9s %9s %8s %18s  %s\n", width, "predictor",
                "h ms", "timing", "rms deg", "max deg", "jitter", "hf jitter", "gain %", "95% interval",
                "tuned");
  s << line;
  for (const PooledRow& row : rows) {
    const std::string hf = std::isnan(row.hf_jitter_deg) ? "-" : fmt("%.4f", row.hf_jitter_deg);
    const std::string gain = std::isnan(row.gain) ? "-" : fmt("%.1f", 100 * row.gain);
    const std::string ci = std::isnan(row.gain_low) ? "-"
                                                    : "[" + fmt("%.1f", 100 * row.gain_low) + ", " +
                                                          fmt("%.1f", 100 * row.gain_high) + "]";
    std::snprintf(line, sizeof line, "  %-*s %6g %-10s %8.3f %8.3f %9.4f %9s %8s %18s  %s\n", width,
                  row.predictor.c_str(), row.horizon_ms, row.timing.c_str(), row.rms_deg, row.max_deg,
                  row.jitter_deg, hf.c_str(), gain.c_str(), ci.c_str(), row.parameter.c_str());
    s << line;
  }
  for (const PooledRow& row : rows)
    if (!row.at_bound.empty() && row.timing == "per_report")
      s << "  tuned at a limit: " << row.predictor << " at " << fmt("%g", row.horizon_ms)
        << " ms: " << row.parameter << " is " << row.at_bound << "; the optimum may lie beyond\n";
  return s.str();
}

std::string pooled_csv(const std::vector<PooledRow>& rows) {
  std::ostringstream s;
  s << "predictor,horizon_ms,timing,predictions,rms_deg,max_deg,jitter_deg,hf_jitter_deg,gain_vs_cv,"
       "gain_ci_low,gain_ci_high\n";
  for (const PooledRow& row : rows)
    s << row.predictor << ',' << fmt("%g", row.horizon_ms) << ',' << row.timing << ',' << row.predictions
      << ',' << fmt("%.6g", row.rms_deg) << ',' << fmt("%.6g", row.max_deg) << ','
      << fmt("%.6g", row.jitter_deg) << ',' << blank_nan(row.hf_jitter_deg) << ',' << blank_nan(row.gain)
      << ',' << blank_nan(row.gain_low) << ',' << blank_nan(row.gain_high) << '\n';
  return s.str();
}

std::string predict_timing_csv(const PredictResult& r) {
  std::ostringstream s;
  s << "predictor,horizon_ms,ns_per_prediction\n";
  for (const PredictRow& row : r.rows)
    if (row.timing == "per_report")  // one cost per predictor and horizon, shared by both timings
      s << row.predictor << ',' << fmt("%g", row.horizon_ms) << ',' << fmt("%.4g", row.ns_per_prediction)
        << '\n';
  return s.str();
}

std::string predict_ranking(const PredictResult& r) {
  std::ostringstream s;
  for (const char* timing : {"per_report", "display"})
    for (const double h : {20.0, 50.0}) {
      const PredictRow* best = nullptr;
      for (const PredictRow& row : r.rows)
        if (row.timing == timing && std::abs(row.horizon_ms - h) < 1e-9 && std::isfinite(row.rms_deg) &&
            (!best || row.rms_deg < best->rms_deg))
          best = &row;
      if (!best) {
        s << "  " << timing << ", " << h << " ms: not evaluated (add it to --horizons)\n";
        continue;
      }
      s << "  " << timing << ", " << h << " ms: first: " << best->predictor << " (rms "
        << fmt("%.3f", best->rms_deg) << " deg";
      if (!best->parameter.empty()) s << ", " << best->parameter;
      s << ")";
      if (const PredictRow* cv = find_row(r, kRankingBaseline, h, timing)) {
        s << "; " << kRankingBaseline << " " << fmt("%.3f", cv->rms_deg) << " deg";
        if (cv->rms_deg < 1e-6)
          s << ": both exact (below 1e-6 deg)";
        else if (best != cv)
          s << ": the best is " << fmt("%.3f", cv->rms_deg - best->rms_deg) << " deg ("
            << fmt("%.1f", 100.0 * (cv->rms_deg - best->rms_deg) / cv->rms_deg) << "%) lower";
      } else {
        s << "; " << kRankingBaseline << " not evaluated";
      }
      s << "\n";
    }
  return s.str();
}

}  // namespace mtp::sim
