// Tests of `mtpsim predict`'s evaluation over several recordings: the tuning search beyond the grid
// (sim/app/predict_tuning.h) on objectives whose minimum is known, the pooled rows and the bootstrap
// interval (sim/app/predict_pool.h) against closed forms and the mediant bound, and the train/test split.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "sim/app/predict_eval.h"
#include "sim/app/predict_pool.h"
#include "sim/app/predict_tuning.h"
#include "sim/app/predictor_spec.h"
#include "tracking/synthetic_motion.h"

namespace {

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using mtp::Duration;
using mtp::TimePoint;
using mtp::sim::PredictMotion;
using mtp::sim::PredictOptions;

const mtp::sim::Tuning& tuning(const char* spec) {
  return *mtp::sim::parse_predictor_spec(spec).tuning;
}

double logit(double x) {
  return std::log(x / (1 - x));
}

// A constant yaw turn reported every `period` for `span`.
struct Turn {
  mtp::tracking::ConstantTurn truth;
  PredictMotion m;
  Turn(double speed_deg_s, Duration period, Duration span, std::string name) : truth(speed_deg_s) {
    std::vector<TimePoint> times;
    for (TimePoint t = TimePoint::origin(); t <= TimePoint::origin() + span; t += period) times.push_back(t);
    m.name = std::move(name);
    m.truth = &truth;
    m.reports = mtp::sim::reports_at(truth, times);
    m.begin = times.front();
    m.end = times.back();
  }
};

// A file's rows for the bootstrap: one predictor "p" and the baseline, at 20 ms per report.
mtp::sim::PredictResult file_rows(double rms_p, double rms_cv, std::int64_t n) {
  mtp::sim::PredictResult r;
  for (const auto& [name, rms] : {std::pair{std::string("p"), rms_p},
                                  std::pair{std::string("constant_velocity:rate=reports"), rms_cv}}) {
    mtp::sim::PredictRow row;
    row.predictor = name;
    row.horizon_ms = 20;
    row.timing = "per_report";
    row.rms_deg = row.max_deg = row.jitter_deg = rms;
    row.hf_jitter_deg = std::nan("");
    row.predictions = n;
    r.rows.push_back(row);
  }
  return r;
}

}  // namespace

TEST_CASE("Tuning keeps a minimum inside the grid at its grid value, evaluating only the grid", "[app]") {
  const auto& t = tuning("alpha_beta_gamma:theta=tuned");
  const auto r = mtp::sim::tune(t, [](double x) { return (x - 0.52) * (x - 0.52); });
  CHECK(r.value == 0.5);  // the nearest grid value (0.05 steps)
  CHECK(r.evaluations == static_cast<int>(t.grid.size()));
  CHECK(r.at_bound.empty());
  CHECK_FALSE(r.beyond_grid);
}

TEST_CASE("Tuning steps past the grid's end on its scale to the bracketed minimum", "[app]") {
  SECTION("alpha above 0.99, on the log-odds scale") {
    const double want = GENERATE(0.995, 0.9985);
    const auto r = mtp::sim::tune(tuning("double_exponential:alpha=tuned"),
                                  [&](double x) { return std::pow(logit(x) - logit(want), 2); });
    CHECK_THAT(logit(r.value), WithinAbs(logit(want), 2e-3));
    CHECK(r.beyond_grid);
    CHECK(r.at_bound.empty());
  }
  SECTION("an acceleration noise below the grid's 10, on the log scale") {
    const auto r = mtp::sim::tune(tuning("kalman:use_gyro=false:accel_noise_deg_s2=tuned"),
                                  [](double x) { return std::pow(std::log(x) - std::log(0.7), 2); });
    CHECK_THAT(r.value, WithinRel(0.7, 2e-3));
    CHECK(r.beyond_grid);
  }
}

TEST_CASE("Tuning says when the value ends at a limit of its search", "[app]") {
  const auto up = mtp::sim::tune(tuning("double_exponential:alpha=tuned"), [](double x) { return 1 - x; });
  CHECK(up.value == 1 - 1e-4);
  CHECK(up.at_bound == "the search's upper limit 0.9999");
  const auto off = mtp::sim::tune(tuning("constant_velocity:rate=reports:adaptive_speed_deg_s=tuned"),
                                  [](double x) { return x; });
  CHECK(off.value == 0);
  CHECK(off.at_bound == "the key's lower limit 0 (off)");
}

TEST_CASE(
    "Pooled rows weight each file by its predictions, and the gain's interval brackets it by the mediant",
    "[app]") {
  mtp::sim::PoolResult pool;
  pool.files = {file_rows(1.0, 2.0, 100), file_rows(3.0, 2.0, 300), file_rows(0.5, 1.0, 50)};
  const auto rows = mtp::sim::pool_rows(pool, {500, 7});
  REQUIRE(rows.size() == 2);
  const double p = std::sqrt((100 * 1.0 + 300 * 9.0 + 50 * 0.25) / 450);
  const double cv = std::sqrt((100 * 4.0 + 300 * 4.0 + 50 * 1.0) / 450);
  CHECK_THAT(rows[0].rms_deg, WithinRel(p, 1e-12));
  CHECK_THAT(rows[0].jitter_deg, WithinRel(p, 1e-12));
  CHECK(rows[0].max_deg == 3.0);
  CHECK(rows[0].predictions == 450);
  CHECK_THAT(rows[0].gain, WithinRel(1 - p / cv, 1e-12));
  CHECK(std::isnan(rows[0].hf_jitter_deg));
  // Every resample's ratio is a mediant of the files' ratios (0.5, 1.5, 0.5): the gain within [−0.5, 0.5].
  CHECK(rows[0].gain_low <= rows[0].gain);
  CHECK(rows[0].gain_high >= rows[0].gain);
  CHECK(rows[0].gain_low >= -0.5);
  CHECK(rows[0].gain_high <= 0.5);
  CHECK(rows[0].gain_high - rows[0].gain_low > 0.1);  // three unlike files: a wide interval
  CHECK(rows[1].gain == 0);
  // The same seed draws the same interval.
  const auto again = mtp::sim::pool_rows(pool, {500, 7});
  CHECK(again[0].gain_low == rows[0].gain_low);
  CHECK(again[0].gain_high == rows[0].gain_high);
  // Files alike: every resample is the same file, the interval a point.
  pool.files = {file_rows(1.0, 2.0, 100), file_rows(1.0, 2.0, 100)};
  const auto alike = mtp::sim::pool_rows(pool, {200, 1});
  CHECK_THAT(alike[0].gain_low, WithinAbs(0.5, 1e-12));
  CHECK_THAT(alike[0].gain_high, WithinAbs(0.5, 1e-12));
}

TEST_CASE("Held over several files, holding the report errs by each file's speed times horizon, pooled",
          "[app]") {
  Turn a(30.0, Duration::ms(10), Duration::s(2), "a"), b(90.0, Duration::ms(20), Duration::s(3), "b");
  PredictOptions o;
  o.predictors = {"none", "constant_velocity:rate=reports"};
  o.horizons_ms = {50};
  const auto pool = mtp::sim::evaluate_pool({&a.m, &b.m}, {&a.m, &b.m}, mtp::sim::PredictSplit::half, o);
  REQUIRE(pool.files.size() == 2);
  const auto* ra = mtp::sim::find_row(pool.files[0], "none", 50, "per_report");
  const auto* rb = mtp::sim::find_row(pool.files[1], "none", 50, "per_report");
  CHECK(ra->predictions == 96);  // t in [1 s, 1.95 s] every 10 ms
  CHECK(rb->predictions == 73);  // t in [1.5 s, 2.94 s] every 20 ms (report 75 of 151 is at 1.5 s)
  const auto rows = mtp::sim::pool_rows(pool);
  const double want = std::sqrt((96 * std::pow(30 * 0.05, 2) + 73 * std::pow(90 * 0.05, 2)) / (96 + 73));
  CHECK_THAT(rows[0].rms_deg, WithinRel(want, 1e-9));
  CHECK(rows[2].rms_deg < 1e-6);  // constant velocity is exact on a constant turn
  // --whole: every instant of both, nothing held out.
  const auto whole = mtp::sim::evaluate_pool({&a.m, &b.m}, {&a.m, &b.m}, mtp::sim::PredictSplit::whole, o);
  CHECK(mtp::sim::find_row(whole.files[0], "none", 50, "per_report")->predictions == 196);
}

TEST_CASE("Train and test: the tuned value is the training files' alone, and a file in both is refused",
          "[app]") {
  Turn train(40.0, Duration::ms(10), Duration::s(2), "train"),
      other(120.0, Duration::ms(16), Duration::s(2), "x");
  mtp::tracking::Sinusoid wave_truth(30.0, 1.3);
  PredictMotion wave = train.m;
  wave.name = "wave";
  wave.truth = &wave_truth;
  std::vector<TimePoint> times;
  for (const auto& r : train.m.reports) times.push_back(r.sensor_time);
  wave.reports = mtp::sim::reports_at(wave_truth, times);
  PredictOptions o;
  o.predictors = {"double_exponential:alpha=tuned"};
  o.horizons_ms = {30};
  o.hold_out = false;
  // The reference: the training file tuned and scored whole, alone.
  const auto alone = mtp::sim::evaluate_predictors(wave, o);
  const std::string want = alone.rows.front().parameter;
  for (const PredictMotion* test : {&train.m, &other.m}) {
    const auto r = mtp::sim::evaluate_pool({&wave}, {test}, mtp::sim::PredictSplit::train_test, o);
    CHECK(r.files.front().rows.front().parameter == want);
    CHECK_THAT(r.files.front().split_text, Contains("tuned on 1 training file (whole)"));
  }
  CHECK_THROWS_WITH(mtp::sim::evaluate_pool({&wave}, {&wave}, mtp::sim::PredictSplit::train_test, o),
                    Contains("wave is given to both --train and --test"));
}
