// predict_eval.h: ranking head-pose predictors on a recorded (or synthetic) motion.
// Models: every predictor fed every report, its prediction h ahead scored against ground truth by the
// rotation vector e = log(q_pred ⊗ q_true⁻¹) (world frame, degrees), at each report's time and at display
// frames, tuned on the first half of the motion and scored on the second; gyro-fed predictors take the
// recording's gyro or a simulated one. Cost: predict_timing.h; names: predictor_spec.h.
// Ignores: position error, transport latency (reports arrive at their sensor time), frame drops.
// Source: docs/models.md, "Ranking predictors: errors, jitter and high-frequency jitter".
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/app/predictor_spec.h"
#include "sim/core/time.h"
#include "tracking/imu/imu_model.h"
#include "tracking/imu/recorded_imu.h"
#include "tracking/motion_source.h"
#include "tracking/predictor.h"
#include "tracking/traces/pose_history.h"
#include "tracking/tracker.h"

namespace mtp::sim {

struct PredictMotion {
  std::string name;                               // for the tables: the file, or the synthetic motion
  const tracking::MotionSource* truth = nullptr;  // ground truth, outliving the evaluation
  std::vector<tracking::TrackerReport> reports;   // in sensor-time order
  TimePoint begin, end;                           // the span ground truth covers
  std::string gyro_source;                        // how the reports' gyro was made; "" when they have none
};

// Reports of `truth` at `times` (increasing), arriving at their sensor time, orientation only.
std::vector<tracking::TrackerReport> reports_at(const tracking::MotionSource& truth,
                                                const std::vector<TimePoint>& times);
// Fills every report's gyro from an ImuModel sampling `truth` (its newest sample at or before the report's
// sensor time; none before the first) and returns the description for gyro_source.
std::string add_simulated_gyro(std::vector<tracking::TrackerReport>& reports,
                               const tracking::MotionSource& truth, TimePoint begin, TimePoint end,
                               const tracking::ImuModelConfig& imu, std::uint64_t seed);
// Fills every report's gyro (and its saturation flag) from a recording's own IMU samples, in the head frame
// (the newest at or before the report's sensor time, if it is at most `max_age` older; none otherwise) and
// returns the description for gyro_source ("recorded gyro: ...", with how many reports got one).
std::string add_recorded_gyro(std::vector<tracking::TrackerReport>& reports, const tracking::RecordedImu& imu,
                              Duration max_age = Duration::ms(20));

struct PredictOptions {
  std::vector<double> horizons_ms{5, 10, 20, 30, 50, 75, 100};
  std::vector<std::string> predictors = default_predictor_specs();  // sim/app/predictor_spec.h
  double ppd = 15;                                                  // pixels per degree
  double display_hz = 90;
  double jitter_cutoff_hz = 5;  // hf_jitter_deg: the error's power above this, at display frames
  bool hold_out = true;         // false: tune and report over the whole motion (closed-form tests only)
};

// One predictor at one horizon in one timing. per_report: at each report's sensor time t, having seen it
// and those before, predict t + h. display: at t_f = t0 + k / display_hz, having seen every report with
// sensor time <= t_f, predict t_f + h. rms, p95, p99 (nearest rank) and max are of |e| over instants at
// or after the split; rms_px = rms_deg × ppd; jitter_deg is the RMS of |e_k − e_{k−1}| over consecutive
// instants (frames, or reports), the shimmer a user sees even where the mean error is small.
struct PredictRow {
  std::string predictor;
  double horizon_ms = 0;
  std::string timing;  // "per_report" or "display"
  double rms_deg = 0, p95_deg = 0, p99_deg = 0, max_deg = 0, rms_px = 0, jitter_deg = 0;
  // The RMS of the error's part above the jitter cut-off (Welch, sim/metrics/error_spectrum.h), degrees;
  // display timing only (its frames are evenly spaced), NaN for per_report.
  double hf_jitter_deg = 0;
  double ns_per_prediction = 0;
  std::int64_t predictions = 0;
  std::string parameter;  // the tuned value ("alpha=0.4"), or ""
  std::string at_bound;   // where the tuned value ended at a limit of its search, which (predict_tuning.h)
};

// Hold-out: tuned parameters (DESP α, ABG θ, the adaptive speed) are chosen per horizon by grid search on
// the per-report RMS of predictions whose target is before `split` (the middle sample's time); every
// reported number is over instants at or after it (the first half is still observed: state, not score).
struct PredictResult {
  std::vector<PredictRow> rows;  // by predictor, then horizon, then timing (per_report first)
  TimePoint split;               // tuning before (targets), reporting from (instants)
  std::string split_text;        // how the split was made, for the output
  double jitter_cutoff_hz = 0;   // the options', for the output
};

// A recording as PredictMotion: its own samples as reports at their times; where `with_gyro`, the
// recording's own gyro (`imu`, when not null) or else one simulated from the recording (seed 1).
PredictMotion trace_motion(const tracking::PoseHistory& truth, std::string name,
                           const tracking::RecordedImu* imu, bool with_gyro);

// Throws std::invalid_argument for an unknown predictor, a horizon <= 0, a display rate <= 0, a jitter
// cut-off outside [0, display rate / 2), or a motion with fewer than 4 reports.
PredictResult evaluate_predictors(const PredictMotion& motion, const PredictOptions& options);

// How recordings are split between tuning and scoring. half: each file tuned on its first half's targets,
// scored from its middle report on (one file: evaluate_predictors with hold_out); whole: tuned and scored
// on whole recordings; train_test: tuned on the whole training files, scored on the whole test files.
enum class PredictSplit { half, whole, train_test };

// Several recordings at once. A tuned key takes one value per predictor and horizon, the one minimising
// the per-report RMS over every fit instant of every fit file together (sim/app/predict_tuning.h); each
// scored file then gets its rows (PredictResult, the same tuned values in each).
struct PoolResult {
  std::vector<PredictResult> files;  // one per scored file, in order
};
// `fit` and `score` are the same files for half and whole; train_test refuses a motion in both.
// Throws std::invalid_argument as evaluate_predictors, and for an empty fit or score list.
PoolResult evaluate_pool(const std::vector<const PredictMotion*>& fit,
                         const std::vector<const PredictMotion*>& score, PredictSplit split,
                         const PredictOptions& options);

// The row of (predictor, horizon, timing), or nullptr.
const PredictRow* find_row(const PredictResult& r, const std::string& predictor, double horizon_ms,
                           const std::string& timing);

}  // namespace mtp::sim
