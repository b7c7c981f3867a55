// Tests of sim/app/predictor_spec: `mtpsim predict --predictors` specs read through the predictor
// registry's factories, as a run's [predictor] table is: the same predictor both ways, the default list
// building exactly the predictors the name-suffix registry built (the class constructors called as it
// called them), and a bad spec an error naming the spec and the key.
#include <catch2/catch.hpp>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/app/predict_eval.h"
#include "sim/app/predictor_spec.h"
#include "sim/config/experiment_config.h"
#include "test_support.h"
#include "tracking/extrapolating_predictor.h"
#include "tracking/kalman_predictor.h"
#include "tracking/smoothing_predictors.h"
#include "tracking/synthetic_motion.h"

using namespace mtp;
using Catch::Matchers::Contains;
using mtp::sim::parse_predictor_spec;

namespace {

// Reports of a sinusoidal head turn at 60 Hz for 3 s with a simulated gyro, and the predictions of `p`
// 30 ms ahead after each (w, x, y, z; NaN before the first).
std::vector<double> predictions(tracking::Predictor& p) {
  static const tracking::Sinusoid truth(25, 0.7, 10, glm::normalize(Vec3(0.2, 1, 0.1)));
  static const std::vector<tracking::TrackerReport> reports = [] {
    std::vector<TimePoint> times;
    for (int i = 0; i < 180; ++i) times.push_back(TimePoint::origin() + Duration::ns(16'666'667) * i);
    auto r = sim::reports_at(truth, times);
    sim::add_simulated_gyro(r, truth, times.front(), times.back(), {}, 1);
    return r;
  }();
  std::vector<double> out;
  for (const tracking::TrackerReport& r : reports) {
    p.observe(r);
    const auto pred = p.predict(r.sensor_time + Duration::ms(30));
    const Quat q = pred ? pred->pose.orientation : Quat(NAN, NAN, NAN, NAN);
    out.insert(out.end(), {q.w, q.x, q.y, q.z});
  }
  return out;
}

// Exactly equal, NaN equal to NaN.
bool same(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])))) return false;
  return true;
}

std::vector<double> of_spec(const std::string& spec, double tuned = 0) {
  return predictions(*parse_predictor_spec(spec).make(tuned)());
}

std::string error_of(const std::string& spec) {
  try {
    parse_predictor_spec(spec);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

std::unique_ptr<tracking::Predictor> extrapolating(tracking::ExtrapolationModel m, tracking::RateSource r,
                                                   double adaptive_deg_s = 0) {
  tracking::ExtrapolatingConfig c;
  c.model = m;
  c.rate = r;
  c.adaptive_speed_rad_s = deg_to_rad(adaptive_deg_s);
  return std::make_unique<tracking::ExtrapolatingPredictor>(c);
}

std::unique_ptr<tracking::Predictor> kalman(double accel_deg_s2, bool use_gyro) {
  tracking::KalmanConfig c;
  c.accel_noise_rad_s2 = deg_to_rad(accel_deg_s2);
  c.use_gyro = use_gyro;
  return std::make_unique<tracking::KalmanPredictor>(c);
}

}  // namespace

TEST_CASE("A [predictor] table gives the same predictions through mtpsim run and through a predict spec",
          "[app]") {
  struct Case {
    const char* table;  // the [predictor] keys of the experiment
    const char* spec;
  };
  const Case cases[] = {
      {"kind = \"kalman\"\nuse_gyro = false\naccel_noise_deg_s2 = 100\n",
       "kalman:use_gyro=false:accel_noise_deg_s2=100"},
      {"kind = \"constant_velocity\"\nrate = \"gyro\"\ndampening = 0.8\n",
       "constant_velocity:rate=gyro:dampening=0.8"},
      {"kind = \"constant_acceleration\"\nadaptive_speed_deg_s = 20\nmax_horizon_ms = 25\n",
       "constant_acceleration:adaptive_speed_deg_s=20:max_horizon_ms=25"},
      {"kind = \"double_exponential\"\nalpha = 0.35\n", "double_exponential:alpha=0.35"},
      {"kind = \"alpha_beta_gamma\"\n", "alpha_beta_gamma"},
      {"", "none"},
  };
  mtp::test::ScratchDir dir("predictor_spec_run");
  for (const Case& c : cases) {
    INFO(c.spec);
    const auto file = mtp::test::write_text(
        dir.path() / "e.toml",
        "[experiment]\nduration_s = 1\n[tracker]\nkind = \"imu_fusion\"\n[predictor]\n" +
            std::string(c.table));
    const sim::ExperimentSpec run = sim::load_experiment(file);
    CHECK(same(predictions(*run.stages.predictor()), of_spec(c.spec)));
  }
}

TEST_CASE("The default predictors are the ten the name-suffix registry built, with the same predictions",
          "[app]") {
  using M = tracking::ExtrapolationModel;
  using R = tracking::RateSource;
  const std::vector<std::string>& d = sim::default_predictor_specs();
  REQUIRE(d.size() == 10);
  // The old name beside each new spec, and what the old registry built for a tuned value.
  CHECK(same(of_spec(d[0]), predictions(*std::make_unique<tracking::HoldPredictor>())));  // none
  CHECK(same(of_spec(d[1]), predictions(*extrapolating(M::constant_velocity, R::reports))));
  CHECK(same(of_spec(d[2]), predictions(*extrapolating(M::constant_acceleration, R::reports))));
  // constant_velocity_adaptive, adaptive_deg_s tuned
  CHECK(same(of_spec(d[3], 20), predictions(*extrapolating(M::constant_velocity, R::reports, 20))));
  CHECK(
      same(of_spec(d[4], 0.45), predictions(*std::make_unique<tracking::DoubleExponentialPredictor>(0.45))));
  CHECK(same(of_spec(d[5], 0.65), predictions(*std::make_unique<tracking::AlphaBetaGammaPredictor>(0.65))));
  CHECK(same(of_spec(d[6], 1000), predictions(*kalman(1000, false))));  // kalman
  CHECK(same(of_spec(d[7], 30), predictions(*kalman(30, true))));       // kalman_gyro
  CHECK(same(of_spec(d[8]), predictions(*extrapolating(M::constant_velocity, R::gyro))));
  CHECK(same(of_spec(d[9]), predictions(*extrapolating(M::constant_acceleration, R::gyro))));
  // The gyro goes to the last three (and the reports carry one only when some predictor takes it).
  for (std::size_t i = 0; i < d.size(); ++i) CHECK(parse_predictor_spec(d[i]).uses_gyro == (i >= 7));
}

TEST_CASE("A predict spec's tuned key is the key set through the same factory", "[app]") {
  const sim::PredictorSpec s = parse_predictor_spec("double_exponential:alpha=tuned:max_horizon_ms=40");
  REQUIRE(s.tuning);
  CHECK(s.tuning->key == "alpha");
  CHECK(same(predictions(*s.make(0.31)()), of_spec("double_exponential:alpha=0.31:max_horizon_ms=40")));
  CHECK(s.label == "double exponential smoothing (LaViola 2003), alpha=tuned, max_horizon_ms=40");
  CHECK(parse_predictor_spec("kalman:accel_noise_deg_s2=tuned").tuning->grid.size() == 7);
  CHECK_FALSE(parse_predictor_spec("kalman").tuning);
}

TEST_CASE("A bad predict spec is an error naming the spec and its key", "[app]") {
  CHECK_THAT(error_of("kalmann"), Contains("'kalmann': unknown predictor kind 'kalmann' (known: none, "
                                           "constant_velocity, constant_acceleration, double_exponential, "
                                           "alpha_beta_gamma, kalman, adaptive_linear, mlp, imm)"));
  CHECK_THAT(error_of("kalman_gyro"), Contains("; it is kalman:accel_noise_deg_s2=tuned now"));
  // An unknown key: the table's strict check, the kind's keys listed, no line or column of the text made.
  const std::string unknown = error_of("kalman:use_gyro=false:acel_noise_deg_s2=100");
  CHECK_THAT(unknown, Contains("'kalman:use_gyro=false:acel_noise_deg_s2=100': key 'acel_noise_deg_s2': "
                               "unknown key (this table takes:"));
  CHECK_THAT(unknown, Contains("accel_noise_deg_s2"));
  CHECK(error_of("kalman:use_gyro=2") ==
        "'kalman:use_gyro=2': key 'use_gyro': expected a boolean (true or false), got an integer");
  CHECK_THAT(
      error_of("double_exponential:alpha=1.5"),
      Contains("'double_exponential:alpha=1.5': key 'alpha': value 1.5 is out of range: must be in (0, 1)"));
  CHECK_THAT(error_of("constant_velocity:rate=gyros"),
             Contains("key 'rate': \"gyros\" is not one of \"auto\", \"gyro\", \"reports\""));
  CHECK_THAT(
      error_of("double_exponential:rate=gyro"),
      Contains("key 'rate': applies only with kind = \"constant_velocity\" or \"constant_acceleration\""));
  CHECK(error_of("kalman:use_gyro") == "'kalman:use_gyro': 'use_gyro' is not KEY=VALUE");
  CHECK(error_of("kalman:use_gyro=true:use_gyro=false") ==
        "'kalman:use_gyro=true:use_gyro=false': key 'use_gyro' given twice");
  CHECK(error_of("kalman:use_gyro=tuned") ==
        "'kalman:use_gyro=tuned': key 'use_gyro' cannot be tuned (kind kalman tunes accel_noise_deg_s2)");
  CHECK(error_of("none:alpha=tuned") ==
        "'none:alpha=tuned': key 'alpha' cannot be tuned (kind none tunes nothing)");
}
