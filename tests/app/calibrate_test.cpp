// mtpsim calibrate: a log that mtpsim wrote with known parameters is fitted back to them; bad logs are
// refused, located; the search and the distance against closed forms; nothing of the user's overwritten.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include "sim/app/calibrate.h"
#include "sim/config/experiment_config.h"
#include "sim/pipeline/experiment.h"
#include "test_support.h"

using namespace mtp;
using namespace mtp::sim;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;

namespace {
// A log in ILLIXR's mtp CSV layout from a run: the three spans per measured refresh, its vblank as the
// wall time (ms).
std::string log_of(const ExperimentResult& r) {
  std::string out = "imu_to_display,predict_to_display,render_to_display,wall_time\n";
  char line[160];
  for (const DisplayedFrame& f : r.frames) {
    std::snprintf(line, sizeof line, "%.6f,%.6f,%.6f,%.6f\n", f.imu_to_display_ms, f.predict_to_display_ms,
                  f.render_to_display_ms, f.vblank.ns_since_origin() * 1e-6);
    out += line;
  }
  return out;
}

std::string rows(int n, const std::string& time_of_row5 = "") {
  std::string out = "wall_time,imu_to_display,predict_to_display,render_to_display\n";
  for (int i = 0; i < n; ++i)
    out += (i == 5 && !time_of_row5.empty() ? time_of_row5 : std::to_string(10.0 * i)) + ",3,0.7,2.5\n";
  return out;
}
}  // namespace

TEST_CASE("A log mtpsim wrote with known parameters is fitted back to them within 0.05 ms", "[cli]") {
  // The log: the demo experiment at seed 7, its IMU's transport latency 1.185 ms and the compositor's
  // mean wake-up delay 0.17 ms; the fit runs the same base at its own seed (1), so the recovered values
  // carry only the two runs' sampling differences.
  test::ScratchDir dir("calibrate_round_trip");
  const auto base = test::source_dir() / "experiments" / "illixr_desktop_demo.toml";
  const ExperimentResult truth = run_experiment(load_experiment(base, 7));
  const auto log = test::write_text(dir.path() / "mtp.csv", log_of(truth));
  const auto out = dir.path() / "fit";
  const test::CliRun r = test::run_mtpsim(
      "calibrate " + test::quoted(log) + " --config " + test::quoted(base) +
      " --fit tracker.imu.latency_ms=0.5:3 --fit compositor.wake_delay_ms=0:0.5 -o " + test::quoted(out));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const nlohmann::json s = nlohmann::json::parse(test::read_text(out / "summary.json"));
  CHECK(s["program"] == "mtpsim");
  CHECK(s["fitted"][0]["key"] == "tracker.imu.latency_ms");
  CHECK_THAT(s["fitted"][0]["value"].get<double>(), WithinAbs(1.185, 0.05));
  CHECK_THAT(s["fitted"][1]["value"].get<double>(), WithinAbs(0.17, 0.05));
  CHECK(s["distance_ms"].get<double>() < 0.05);
  // The fitted config runs, and holds the fitted values.
  const ExperimentSpec fitted = load_experiment(out / "fitted.toml");
  CHECK_THAT(fitted.loop.compositor.wake_delay.millis(),
             WithinAbs(s["fitted"][1]["value"].get<double>(), 1e-6));
  CHECK_THAT(test::read_text(out / "calibration.csv"), Contains("imu_to_display,mean,"));
  CHECK_THAT(r.output, Contains("predict_to_display"));
}

TEST_CASE("A log with a missing column, a wall_time going back or under 100 rows is refused, located",
          "[cli]") {
  test::ScratchDir dir("calibrate_bad_logs");
  const LogColumns c;
  const auto bad = [&](const std::string& name, const std::string& text) {
    return read_runtime_log(test::write_text(dir.path() / name, text), c);
  };
  CHECK_THROWS_WITH(bad("cols.csv", "wall_time,imu_to_display,render_to_display\n1,2,3\n"),
                    Contains("cols.csv:1: no column 'predict_to_display'"));
  CHECK_THROWS_WITH(bad("back.csv", rows(200, "35")),
                    Contains("back.csv:7: column 'wall_time': 35 goes back"));
  CHECK_THROWS_WITH(bad("short.csv", rows(99)),
                    Contains("short.csv: 99 rows; calibrating needs at least 100"));
  CHECK_THROWS_WITH(bad("nan.csv", rows(200, "x")),
                    Contains("nan.csv:7: column 'wall_time': 'x' is not a finite number"));
  CHECK(bad("ok.csv", rows(100)).spans[2].size() == 100);
  // Columns named by flags.
  LogColumns named;
  named.wall_time = "t";
  CHECK_THROWS_WITH(read_runtime_log(dir.path() / "ok.csv", named), Contains("ok.csv:1: no column 't'"));
  // Through the CLI: exit 1, the message, and no results.
  const auto base = test::source_dir() / "experiments" / "illixr_desktop_demo.toml";
  const test::CliRun r = test::run_mtpsim(
      "calibrate " + test::quoted(dir.path() / "short.csv") + " --config " + test::quoted(base) +
      " --fit app.render_time_ms=1:5 -o " + test::quoted(dir.path() / "res"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("short.csv: 99 rows"));
  CHECK_FALSE(std::filesystem::exists(dir.path() / "res"));
}

TEST_CASE("calibrate never writes over a file mtpsim did not write, and refuses a malformed --fit", "[cli]") {
  test::ScratchDir dir("calibrate_outputs");
  const auto log = test::write_text(dir.path() / "mtp.csv", rows(150));
  const auto mine = test::write_text(dir.path() / "mine.txt", "keep me\n");
  const auto base = test::source_dir() / "experiments" / "illixr_desktop_demo.toml";
  const test::CliRun r =
      test::run_mtpsim("calibrate " + test::quoted(log) + " --config " + test::quoted(base) +
                       " --fit app.render_time_ms=1:5 -o " + test::quoted(mine));
  CHECK(r.exit_code == 1);
  CHECK(test::read_text(mine) == "keep me\n");
  for (const char* spec :
       {"app.render_time_ms", "app.render_time_ms=5:1", "=1:2", "app.render_time_ms=a:2"}) {
    INFO(spec);
    CHECK_THROWS_AS(parse_fit_key(spec), std::invalid_argument);
  }
  const FitKey k = parse_fit_key("tracker.imu.latency_ms=-1:2.5");
  CHECK(k.key == "tracker.imu.latency_ms");
  CHECK(k.lo == -1);
  CHECK(k.hi == 2.5);
  const test::CliRun u =
      test::run_mtpsim("calibrate " + test::quoted(log) + " --config " + test::quoted(base) +
                       " --fit app.render_time_ms -o " + test::quoted(dir.path() / "r2"));
  CHECK(u.exit_code == 2);
  CHECK_THAT(u.output, Contains("--fit 'app.render_time_ms'"));
}

TEST_CASE(
    "The coordinate search finds a quadratic's minimum and the quantile distance is the RMS quantile gap",
    "[app]") {
  // (x - 0.3)^2 + 4 (y + 1.7)^2 over [-2, 2] x [-3, 1]: the minimum within the last step (range / 2^10).
  const FitResult r = coordinate_search({{"x", -2, 2}, {"y", -3, 1}}, [](const std::vector<double>& v) {
    return (v[0] - 0.3) * (v[0] - 0.3) + 4 * (v[1] + 1.7) * (v[1] + 1.7);
  });
  CHECK_THAT(r.values[0], WithinAbs(0.3, 4.0 / 1024));
  CHECK_THAT(r.values[1], WithinAbs(-1.7, 4.0 / 1024));
  // Shifting every span by c moves every quantile by c: the distance is |c|.
  std::array<std::vector<double>, 3> a, b;
  for (int i = 0; i < 500; ++i)
    for (std::size_t k = 0; k < 3; ++k) {
      a[k].push_back(std::sin(i * 1.0 + k));
      b[k].push_back(std::sin(i * 1.0 + k) + 0.25);
    }
  CHECK_THAT(quantile_distance(a, b), WithinAbs(0.25, 1e-12));
  CHECK(quantile_distance(a, a) == 0);
  CHECK_THAT(quantile_of({1, 2, 3, 4}, 0.5), WithinAbs(2.5, 1e-15));
}

TEST_CASE(
    "calibrate --plot draws calibration.png where a Python imports matplotlib, and says so where none can",
    "[cli]") {
  test::ScratchDir dir("calibrate_plot");
  const auto base = test::source_dir() / "experiments" / "illixr_desktop_demo.toml";
  const auto log = test::write_text(dir.path() / "mtp.csv", log_of(run_experiment(load_experiment(base, 3))));
  const std::string fit =
      " --config " + test::quoted(base) + " --fit tracker.imu.latency_ms=1:1.4 --plot -o ";
  // /bin/false imports nothing: no plot, one line saying so, the rest written.
  const test::CliRun none = test::run_mtpsim("calibrate " + test::quoted(log) + fit +
                                             test::quoted(dir.path() / "a") + " --python /bin/false");
  INFO(none.output);
  REQUIRE(none.exit_code == 0);
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") != 0) {
    CHECK_THAT(none.output, Contains("no plot"));
    WARN("skipped: /usr/bin/python3 does not import matplotlib (scripts/install-deps.sh installs it)");
    return;
  }
  CHECK_THAT(none.output, Contains("plot drawn with /usr/bin/python3 (/bin/false cannot import matplotlib)"));
  CHECK(std::filesystem::exists(dir.path() / "a" / "calibration.png"));
  const nlohmann::json s = nlohmann::json::parse(test::read_text(dir.path() / "a" / "summary.json"));
  CHECK(s["files"].dump() == R"(["fitted.toml","calibration.csv","calibration.png","summary.json"])");
  // calibration.csv holds the 19 quantile levels the distance compares, per span.
  CHECK_THAT(test::read_text(dir.path() / "a" / "calibration.csv"), Contains("render_to_display,q95,"));
}
