#include "sim/app/predict_eval.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "sim/app/predict_timing.h"
#include "sim/app/predict_tuning.h"
#include "sim/app/predictor_spec.h"
#include "sim/core/format.h"
#include "sim/metrics/error_spectrum.h"

namespace mtp::sim {

using tracking::TrackerReport;

namespace {
// Error vectors (degrees) at the evaluation instants of one timing, in order; `valid` false where no
// prediction was made or the instant is outside the scored set (so jitter pairs only consecutive ones).
struct Errors {
  std::vector<Vec3> e;
  std::vector<std::uint8_t> valid;
};

enum class Scored { fit, report, all };

// Which instants count: fit = targets up to the split; report = instants from the split.
bool counts(Scored s, TimePoint instant, TimePoint target, TimePoint split) {
  switch (s) {
    case Scored::fit:
      return target <= split;
    case Scored::report:
      return instant >= split;
    case Scored::all:
      break;
  }
  return true;
}

Vec3 error_deg(const Quat& predicted, const Quat& truth) {
  return rotation_vector(predicted * glm::conjugate(truth)) * (180.0 / kPi);
}

Errors per_report(const PredictMotion& m, const tracking::PredictorFactory& make, Duration h, Scored s,
                  TimePoint split) {
  const auto p = make();
  Errors out;
  out.e.reserve(m.reports.size());
  for (const TrackerReport& r : m.reports) {
    p->observe(r);
    const TimePoint target = r.sensor_time + h;
    const auto pred = p->predict(target);
    const bool ok = pred && target <= m.end && counts(s, r.sensor_time, target, split);
    out.e.push_back(ok ? error_deg(pred->pose.orientation, m.truth->pose_at(target).pose.orientation)
                       : Vec3(0));
    out.valid.push_back(ok ? 1 : 0);
  }
  return out;
}

Errors display(const PredictMotion& m, const tracking::PredictorFactory& make, Duration h, double hz,
               Scored s, TimePoint split) {
  const auto p = make();
  Errors out;
  std::size_t next = 0;
  for (std::int64_t f = 0;; ++f) {
    const TimePoint t = m.begin + Duration::from_seconds(static_cast<double>(f) / hz);
    const TimePoint target = t + h;
    if (target > m.end) break;
    while (next < m.reports.size() && m.reports[next].sensor_time <= t) p->observe(m.reports[next++]);
    std::optional<tracking::Prediction> pred;
    if (next > 0) pred = p->predict(target);
    const bool ok = pred && counts(s, t, target, split);
    out.e.push_back(ok ? error_deg(pred->pose.orientation, m.truth->pose_at(target).pose.orientation)
                       : Vec3(0));
    out.valid.push_back(ok ? 1 : 0);
  }
  return out;
}

double rms_of(const Errors& x) {
  double sum = 0;
  std::int64_t n = 0;
  for (std::size_t i = 0; i < x.e.size(); ++i)
    if (x.valid[i]) {
      sum += glm::dot(x.e[i], x.e[i]);
      ++n;
    }
  return n ? std::sqrt(sum / static_cast<double>(n)) : std::numeric_limits<double>::infinity();
}

void fill_stats(const Errors& x, double ppd, PredictRow& row, double display_hz, double cutoff_hz) {
  row.hf_jitter_deg = row.timing == "display" ? metrics::power_above(x.e, x.valid, display_hz, cutoff_hz).rms
                                              : std::numeric_limits<double>::quiet_NaN();
  std::vector<double> a;
  double jitter_sum = 0;
  std::int64_t pairs = 0;
  for (std::size_t i = 0; i < x.e.size(); ++i) {
    if (!x.valid[i]) continue;
    a.push_back(glm::length(x.e[i]));
    if (i > 0 && x.valid[i - 1]) {
      const Vec3 d = x.e[i] - x.e[i - 1];
      jitter_sum += glm::dot(d, d);
      ++pairs;
    }
  }
  row.predictions = static_cast<std::int64_t>(a.size());
  if (a.empty()) {
    row.rms_deg = row.p95_deg = row.p99_deg = row.max_deg = row.rms_px = row.jitter_deg =
        std::numeric_limits<double>::quiet_NaN();
    return;
  }
  row.rms_deg = rms_of(x);
  std::sort(a.begin(), a.end());
  auto rank = [&](double q) {
    const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(a.size())));
    return a[std::clamp<std::size_t>(i, 1, a.size()) - 1];
  };
  row.p95_deg = rank(0.95);
  row.p99_deg = rank(0.99);
  row.max_deg = a.back();
  row.rms_px = row.rms_deg * ppd;
  row.jitter_deg = pairs ? std::sqrt(jitter_sum / static_cast<double>(pairs)) : 0.0;
}

}  // namespace

std::vector<TrackerReport> reports_at(const tracking::MotionSource& truth,
                                      const std::vector<TimePoint>& times) {
  std::vector<TrackerReport> out;
  out.reserve(times.size());
  for (std::size_t i = 0; i < times.size(); ++i) {
    TrackerReport r;
    r.sensor_time = r.arrival = times[i];
    r.pose = truth.pose_at(times[i]).pose;
    r.sequence = i;
    out.push_back(r);
  }
  return out;
}

std::string add_simulated_gyro(std::vector<TrackerReport>& reports, const tracking::MotionSource& truth,
                               TimePoint begin, TimePoint end, const tracking::ImuModelConfig& imu,
                               std::uint64_t seed) {
  tracking::ImuModel model(truth, imu, seed, begin, "predict_imu");
  const std::vector<tracking::ImuSample> s = model.generate_until(end);
  std::size_t j = 0;
  for (TrackerReport& r : reports) {
    while (j < s.size() && s[j].sample_time <= r.sensor_time) ++j;
    if (j == 0) continue;
    r.gyro_rad_s = s[j - 1].gyro_rad_s;
    r.gyro_saturated = s[j - 1].gyro_saturated;
  }
  return "gyro simulated by the IMU model from the recorded motion (" + fmt("%.0f", imu.rate_hz) +
         " Hz, noise " + fmt("%.3g", imu.gyro_noise_deg_s_rt_hz) + " deg/s/sqrt(Hz), +-" +
         fmt("%.0f", imu.gyro_full_scale_deg_s) + " deg/s, seed " + std::to_string(seed) + ")";
}

std::string add_recorded_gyro(std::vector<TrackerReport>& reports, const tracking::RecordedImu& imu,
                              Duration max_age) {
  const auto& s = imu.samples;
  std::size_t j = 0, filled = 0, saturated = 0;
  for (TrackerReport& r : reports) {
    while (j < s.size() && s[j].sample_time <= r.sensor_time) ++j;
    if (j == 0 || r.sensor_time - s[j - 1].sample_time > max_age) continue;
    r.gyro_rad_s = s[j - 1].gyro_rad_s;
    r.gyro_saturated = s[j - 1].gyro_saturated;
    ++filled;
    saturated += r.gyro_saturated;
  }
  return "recorded gyro: " + imu.source + " (" + std::to_string(s.size()) + " samples; " +
         std::to_string(filled) + " of " + std::to_string(reports.size()) + " reports have one at most " +
         fmt("%g", max_age.millis()) + " ms old, " + std::to_string(saturated) + " of them saturated)";
}

PredictMotion trace_motion(const tracking::PoseHistory& truth, std::string name,
                           const tracking::RecordedImu* imu, bool with_gyro) {
  PredictMotion m;
  m.name = std::move(name);
  m.truth = &truth;
  m.begin = truth.begin();
  m.end = truth.end();
  std::vector<TimePoint> times;
  times.reserve(truth.size());
  for (std::size_t i = 0; i < truth.size(); ++i) times.push_back(truth.time(i));
  m.reports = reports_at(truth, times);
  if (with_gyro)
    m.gyro_source = imu ? add_recorded_gyro(m.reports, *imu)
                        : add_simulated_gyro(m.reports, truth, m.begin, m.end, {}, 1);
  return m;
}

namespace {

void check_options(const PredictOptions& o) {
  if (!(o.display_hz > 0)) throw std::invalid_argument("--display-hz must be > 0");
  if (!(o.ppd > 0)) throw std::invalid_argument("--ppd must be > 0");
  if (!(o.jitter_cutoff_hz >= 0 && o.jitter_cutoff_hz < o.display_hz / 2))
    throw std::invalid_argument("--jitter-cutoff-hz must be in [0, display rate / 2)");
  for (const double h : o.horizons_ms)
    if (!(h > 0) || h > 10'000)
      throw std::invalid_argument("horizon " + fmt("%g", h) + " ms: must be in (0, 10000]");
}

// One file as the evaluation sees it: which instants tune, which score, split where.
struct Scope {
  const PredictMotion* m;
  Scored fit, report;
  TimePoint split;
};

TimePoint middle_report(const PredictMotion& m) {
  return m.reports[m.reports.size() / 2].sensor_time;
}

std::string split_text(const PredictMotion& m, PredictSplit split, std::size_t fit_files) {
  const TimePoint mid = middle_report(m);
  switch (split) {
    case PredictSplit::half:
      return "tuned on targets in [0.000, " + fmt("%.3f", (mid - m.begin).seconds()) +
             "] s, reported on instants in [" + fmt("%.3f", (mid - m.begin).seconds()) + ", " +
             fmt("%.3f", (m.end - m.begin).seconds()) + "] s (split at report " +
             std::to_string(m.reports.size() / 2) + " of " + std::to_string(m.reports.size()) + ")";
    case PredictSplit::whole:
      return "no hold-out: tuned and reported over the whole motion";
    case PredictSplit::train_test:
      break;
  }
  return "tuned on " + std::to_string(fit_files) + " training file" + (fit_files == 1 ? "" : "s") +
         " (whole), reported over the whole motion";
}

Scope scope_of(const PredictMotion& m, PredictSplit split) {
  if (split == PredictSplit::half) return {&m, Scored::fit, Scored::report, middle_report(m)};
  return {&m, Scored::all, Scored::all, middle_report(m)};
}

// The per-report RMS of `make` at `h` over every fit instant of `fit`, pooled.
double pooled_fit_rms(const std::vector<Scope>& fit, const tracking::PredictorFactory& make, Duration h) {
  double sum = 0;
  std::int64_t n = 0;
  for (const Scope& s : fit) {
    const Errors e = per_report(*s.m, make, h, s.fit, s.split);
    for (std::size_t i = 0; i < e.e.size(); ++i)
      if (e.valid[i]) {
        sum += glm::dot(e.e[i], e.e[i]);
        ++n;
      }
  }
  return n ? std::sqrt(sum / static_cast<double>(n)) : std::numeric_limits<double>::infinity();
}

// The rows of one predictor at one horizon on one scored file, its tuned value given.
void score_rows(const Scope& s, const PredictorSpec& spec, double h_ms, double param,
                const std::string& shown, const std::string& at_bound, const PredictOptions& o,
                PredictResult& r) {
  const Duration h = Duration::from_ms(h_ms);
  const tracking::PredictorFactory make = spec.make(param);
  const double ns = cost_ns(*s.m, make, h);
  for (const char* timing : {"per_report", "display"}) {
    PredictRow row;
    row.predictor = spec.name;
    row.horizon_ms = h_ms;
    row.timing = timing;
    row.parameter = shown;
    row.at_bound = at_bound;
    row.ns_per_prediction = ns;
    const Errors e = row.timing == "per_report" ? per_report(*s.m, make, h, s.report, s.split)
                                                : display(*s.m, make, h, o.display_hz, s.report, s.split);
    fill_stats(e, o.ppd, row, o.display_hz, o.jitter_cutoff_hz);
    r.rows.push_back(row);
  }
}

}  // namespace

PoolResult evaluate_pool(const std::vector<const PredictMotion*>& fit_files,
                         const std::vector<const PredictMotion*>& score_files, PredictSplit split,
                         const PredictOptions& o) {
  if (fit_files.empty() || score_files.empty())
    throw std::invalid_argument(std::string("no ") + (fit_files.empty() ? "training" : "test") +
                                " recordings to rank predictors on");
  for (const auto* list : {&fit_files, &score_files})
    for (const PredictMotion* m : *list)
      if (m->reports.size() < 4)
        throw std::invalid_argument(m->name + ": too few reports to rank predictors (at least 4)");
  if (split == PredictSplit::train_test)
    for (const PredictMotion* a : fit_files)
      for (const PredictMotion* b : score_files)
        if (a == b)
          throw std::invalid_argument(a->name +
                                      " is given to both --train and --test: a file scored must "
                                      "not be one the tuning saw");
  check_options(o);
  std::vector<PredictorSpec> specs;
  for (const std::string& n : o.predictors) specs.push_back(parse_predictor_spec(n));
  std::vector<Scope> fit, score;
  for (const PredictMotion* m : fit_files) fit.push_back(scope_of(*m, split));
  PoolResult pool;
  for (const PredictMotion* m : score_files) {
    score.push_back(scope_of(*m, split));
    PredictResult r;
    r.jitter_cutoff_hz = o.jitter_cutoff_hz;
    r.split = middle_report(*m);
    r.split_text = split_text(*m, split, fit_files.size());
    pool.files.push_back(r);
  }
  for (const PredictorSpec& spec : specs)
    for (const double h_ms : o.horizons_ms) {
      TunedValue tuned;
      std::string shown;
      if (spec.tuning) {
        const Duration h = Duration::from_ms(h_ms);
        tuned = tune(*spec.tuning, [&](double v) { return pooled_fit_rms(fit, spec.make(v), h); });
        shown = std::string(spec.tuning->shown) + "=" + fmt("%g", tuned.value);
      }
      for (std::size_t i = 0; i < score.size(); ++i)
        score_rows(score[i], spec, h_ms, tuned.value, shown, tuned.at_bound, o, pool.files[i]);
    }
  return pool;
}

PredictResult evaluate_predictors(const PredictMotion& m, const PredictOptions& o) {
  return evaluate_pool({&m}, {&m}, o.hold_out ? PredictSplit::half : PredictSplit::whole, o).files.front();
}

const PredictRow* find_row(const PredictResult& r, const std::string& predictor, double horizon_ms,
                           const std::string& timing) {
  for (const PredictRow& row : r.rows)
    if (row.predictor == predictor && std::abs(row.horizon_ms - horizon_ms) < 1e-9 && row.timing == timing)
      return &row;
  return nullptr;
}

}  // namespace mtp::sim
