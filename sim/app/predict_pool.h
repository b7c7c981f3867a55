// predict_pool.h: `mtpsim predict`'s rows pooled over several recordings, with a bootstrap interval.
// Models: each predictor, horizon and timing over every scored file together, each file weighted by its
// predictions: rms = √(Σ nᵢ·rmsᵢ² / Σ nᵢ), the same for jitter and hf jitter (their per-file means of
// squares weighted by nᵢ), max the largest; the gain over constant velocity 1 − rms / rms_cv; its 95 %
// interval by the percentile bootstrap over files (Efron & Tibshirani 1993, ch. 13): the files drawn
// with replacement, a seeded std::mt19937_64 (index = draw mod files), 2.5th and 97.5th percentiles.
// Ignores: dependence within a file (a file is the unit resampled), the pooled p95/p99 (not poolable).
// Source: docs/models.md, "Pooling recordings".
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim/app/predict_eval.h"

namespace mtp::sim {

struct PooledRow {
  std::string predictor;
  double horizon_ms = 0;
  std::string timing;
  std::int64_t predictions = 0;
  double rms_deg = 0, max_deg = 0, jitter_deg = 0, hf_jitter_deg = 0;  // hf: NaN for per_report
  // 1 − rms / rms of constant velocity (the ranking's baseline) and its bootstrap interval; NaN without it.
  double gain = 0, gain_low = 0, gain_high = 0;
  std::string parameter, at_bound;
};

struct BootstrapOptions {
  int resamples = 2000;
  std::uint64_t seed = 1;
};

// The pooled rows, in the files' row order (every file has the same rows).
std::vector<PooledRow> pool_rows(const PoolResult& pool, const BootstrapOptions& bootstrap = {});

}  // namespace mtp::sim
