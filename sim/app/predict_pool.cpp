#include "sim/app/predict_pool.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "sim/app/predict_output.h"

namespace mtp::sim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Σ n·rms² and Σ n of one row over the files in `draw` (indices, repeats allowed).
double pooled_rms(const PoolResult& pool, std::size_t row, const std::vector<std::size_t>& draw) {
  double sum = 0, n = 0;
  for (const std::size_t f : draw) {
    const PredictRow& r = pool.files[f].rows[row];
    if (r.predictions == 0) continue;
    sum += static_cast<double>(r.predictions) * r.rms_deg * r.rms_deg;
    n += static_cast<double>(r.predictions);
  }
  return n > 0 ? std::sqrt(sum / n) : kNaN;
}

// The row index of constant velocity at the same horizon and timing, or -1.
long baseline_of(const PredictResult& r, std::size_t row) {
  for (std::size_t i = 0; i < r.rows.size(); ++i)
    if (r.rows[i].predictor == kRankingBaseline && r.rows[i].horizon_ms == r.rows[row].horizon_ms &&
        r.rows[i].timing == r.rows[row].timing)
      return static_cast<long>(i);
  return -1;
}

double percentile(std::vector<double> v, double q) {  // linear between order statistics
  std::sort(v.begin(), v.end());
  const double at = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(at));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (at - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

PooledRow pooled_row(const PoolResult& pool, std::size_t row) {
  const PredictRow& first = pool.files.front().rows[row];
  PooledRow p;
  p.predictor = first.predictor;
  p.horizon_ms = first.horizon_ms;
  p.timing = first.timing;
  p.parameter = first.parameter;
  p.at_bound = first.at_bound;
  double jitter = 0, hf = 0, n = 0;
  for (const PredictResult& f : pool.files) {
    const PredictRow& r = f.rows[row];
    if (r.predictions == 0) continue;
    const auto w = static_cast<double>(r.predictions);
    p.predictions += r.predictions;
    p.max_deg = std::max(p.max_deg, r.max_deg);
    jitter += w * r.jitter_deg * r.jitter_deg;
    hf += w * r.hf_jitter_deg * r.hf_jitter_deg;
    n += w;
  }
  std::vector<std::size_t> all(pool.files.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  p.rms_deg = pooled_rms(pool, row, all);
  p.jitter_deg = n > 0 ? std::sqrt(jitter / n) : kNaN;
  p.hf_jitter_deg = n > 0 ? std::sqrt(hf / n) : kNaN;  // NaN per report: NaN in, NaN out
  return p;
}

}  // namespace

std::vector<PooledRow> pool_rows(const PoolResult& pool, const BootstrapOptions& b) {
  std::vector<PooledRow> out;
  if (pool.files.empty()) return out;
  const std::size_t rows = pool.files.front().rows.size(), files = pool.files.size();
  // The draws, the same for every row (so the intervals are of one resampling).
  std::mt19937_64 rng(b.seed);
  std::vector<std::vector<std::size_t>> draws(static_cast<std::size_t>(b.resamples),
                                              std::vector<std::size_t>(files));
  for (auto& d : draws)
    for (std::size_t& i : d) i = static_cast<std::size_t>(rng() % files);
  for (std::size_t row = 0; row < rows; ++row) {
    PooledRow p = pooled_row(pool, row);
    const long cv = baseline_of(pool.files.front(), row);
    p.gain = p.gain_low = p.gain_high = kNaN;
    if (cv >= 0) {
      std::vector<std::size_t> all(files);
      for (std::size_t i = 0; i < files; ++i) all[i] = i;
      const auto c = static_cast<std::size_t>(cv);
      p.gain = 1 - p.rms_deg / pooled_rms(pool, c, all);
      std::vector<double> gains;
      for (const auto& d : draws) {
        const double g = 1 - pooled_rms(pool, row, d) / pooled_rms(pool, c, d);
        if (std::isfinite(g)) gains.push_back(g);
      }
      if (!gains.empty()) {
        p.gain_low = percentile(gains, 0.025);
        p.gain_high = percentile(gains, 0.975);
      }
    }
    out.push_back(p);
  }
  return out;
}

}  // namespace mtp::sim
