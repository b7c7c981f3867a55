// End-to-end tests of `mtpsim predict` (sim/app/predict_command.cpp): its outputs on a trace of known
// motion, and its refusals of bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "test_support.h"

using Catch::Matchers::Contains;
using mtp::test::quoted;
using mtp::test::run_mtpsim;

namespace {

// A Nasrabadi-format trace of a constant 90 deg/s turn about the file's y axis, sampled every 16 ms (4 s).
std::filesystem::path write_turn(const std::filesystem::path& dir) {
  const auto file = dir / "turn.csv";
  std::ofstream out(file);
  for (int i = 0; i <= 250; ++i) {
    const double t = 0.016 * i, angle = 90.0 * t * (3.14159265358979323846 / 180.0);
    // q = (qx, qy, qz, qw) about +y; the view vector v = diag(-1, 1, -1)·R(q)·(0, 0, -1) = (sin, 0, cos).
    char line[200];
    std::snprintf(line, sizeof line, "%.3f,0,%.12f,0,%.12f,%.12f,0,%.12f\n", t, std::sin(angle / 2),
                  std::cos(angle / 2), std::sin(angle), std::cos(angle));
    out << line;
  }
  return file;
}

// The CSV's lines, split at commas.
std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& f) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(mtp::test::read_text(f));
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

}  // namespace

TEST_CASE("mtpsim predict on a constant turn writes the table, the CSV and a summary with the right errors",
          "[app]") {
  mtp::test::ScratchDir dir("predict_turn");
  const auto trace = write_turn(dir.path());
  const auto r =
      run_mtpsim("predict " + quoted(trace) +
                 " --format nasrabadi --horizons 20,50 --predictors none,constant_velocity:rate=reports -o " +
                 quoted(dir.path() / "out"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("split: tuned on targets in"));
  CHECK_THAT(r.output, Contains("per_report, 50 ms: first: constant_velocity:rate=reports"));
  const auto rows = read_csv(dir.path() / "out" / "predict.csv");
  REQUIRE(rows.size() == 1 + 2 * 2 * 2);
  const std::vector<std::string> header = {"predictor",  "horizon_ms",   "timing",  "rms_deg",
                                           "p95_deg",    "p99_deg",      "max_deg", "rms_px",
                                           "jitter_deg", "hf_jitter_deg"};
  CHECK(rows[0] == header);
  int checked = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    auto c = rows[i];
    REQUIRE(c.size() == (c[2] == "per_report" ? 9 : 10));  // getline drops the empty last cell
    c.resize(10);
    INFO(c[0] << " " << c[1] << " " << c[2]);
    const double h = std::stod(c[1]), rms = std::stod(c[3]);
    if (c[0] == "constant_velocity:rate=reports") CHECK(rms < 1e-4);
    if (c[0] == "none" && c[2] == "per_report") {
      CHECK(rms == Approx(90.0 * h / 1000).epsilon(1e-4));
      CHECK(std::stod(c[7]) == Approx(15 * 90.0 * h / 1000).epsilon(1e-4));
    }
    // Display frames see reports up to 16 ms old: the held error lies between 90·h and 90·(h + 16 ms).
    if (c[0] == "none" && c[2] == "display") {
      CHECK(rms > 90.0 * h / 1000);
      CHECK(std::stod(c[6]) <= 90.0 * (h + 16) / 1000 + 1e-4);
    }
    CHECK(c[9].empty() == (c[2] == "per_report"));  // hf jitter: display frames only
    ++checked;
  }
  CHECK(checked == 8);
  // The wall-clock cost, once per predictor and horizon (it does not depend on the timing), apart.
  const auto timing = read_csv(dir.path() / "out" / "predict_timing.csv");
  REQUIRE(timing.size() == 1 + 2 * 2);
  CHECK(timing[0] == std::vector<std::string>{"predictor", "horizon_ms", "ns_per_prediction"});
  for (std::size_t i = 1; i < timing.size(); ++i) {
    REQUIRE(timing[i].size() == 3);
    CHECK(timing[i][0] == (i <= 2 ? "none" : "constant_velocity:rate=reports"));
    CHECK(timing[i][1] == (i % 2 ? "20" : "50"));
    CHECK(std::stod(timing[i][2]) > 0);
  }
  nlohmann::json s;
  std::ifstream(dir.path() / "out" / "summary.json") >> s;
  CHECK(s["program"] == "mtpsim");
  CHECK(s["command"] == "predict");
  CHECK(s["reports"] == 251);
  CHECK_THAT(s["definitions"]["jitter_deg"].get<std::string>(), Contains("consecutive"));
  CHECK_THAT(s["definitions"]["hf_jitter_deg"].get<std::string>(), Contains("Welch"));
  CHECK(s["jitter_cutoff_hz"].get<double>() == 5.0);
  CHECK_THAT(s["definitions"]["ns_per_prediction"].get<std::string>(), Contains("predict_timing.csv"));
  // The plot is drawn where matplotlib is available; otherwise the command says so and still succeeds.
  if (!std::filesystem::exists(dir.path() / "out" / "predict_rms.png"))
    CHECK_THAT(r.output, Contains("no plot:"));
}

TEST_CASE(
    "Two mtpsim predict runs of one trace write byte-identical results, and only the timing file differs",
    "[app]") {
  mtp::test::ScratchDir dir("predict_twice");
  const auto trace = write_turn(dir.path());
  const auto run = [&](const char* out) {
    const auto r =
        run_mtpsim("predict " + quoted(trace) +
                   " --format nasrabadi --horizons 20,50 --predictors none,constant_velocity,kalman -o " +
                   quoted(dir.path() / out));
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
  };
  run("a");
  run("b");
  for (const char* f : {"predict.csv", "summary.json"}) {
    INFO(f);
    CHECK(mtp::test::read_text(dir.path() / "a" / f) == mtp::test::read_text(dir.path() / "b" / f));
  }
  // Wall-clock times never enter a result file: they are all in predict_timing.csv.
  CHECK_THAT(mtp::test::read_text(dir.path() / "a" / "predict.csv"), !Contains("ns_per_prediction"));
  CHECK(std::filesystem::exists(dir.path() / "a" / "predict_timing.csv"));
}

TEST_CASE("mtpsim predict refuses a bad trace, option or key with a message naming it and writes nothing",
          "[app]") {
  mtp::test::ScratchDir dir("predict_bad");
  const auto out = dir.path() / "out";
  const auto missing =
      run_mtpsim("predict " + quoted(dir.path() / "nope.csv") + " --format nasrabadi -o " + quoted(out));
  CHECK(missing.exit_code == 1);
  CHECK_THAT(missing.output, Contains("nope.csv"));
  CHECK_FALSE(std::filesystem::exists(out));

  const auto bad_row = mtp::test::source_dir() / "tests" / "data" / "traces" / "nasrabadi_bad_number.csv";
  const auto row = run_mtpsim("predict " + quoted(bad_row) + " --format nasrabadi -o " + quoted(out));
  CHECK(row.exit_code == 1);
  CHECK_THAT(row.output, Contains("nasrabadi_bad_number.csv:"));
  CHECK_FALSE(std::filesystem::exists(out));

  const auto trace = write_turn(dir.path());
  const auto pred = run_mtpsim("predict " + quoted(trace) +
                               " --format nasrabadi --predictors none,kalmann -o " + quoted(out));
  CHECK(pred.exit_code == 2);
  CHECK_THAT(pred.output,
             Contains("--predictors: 'kalmann': unknown predictor kind 'kalmann' (known: none,"));
  CHECK_FALSE(std::filesystem::exists(out));
  const auto spec_key =
      run_mtpsim("predict " + quoted(trace) +
                 " --format nasrabadi --predictors none,kalman:use_gyro=maybe -o " + quoted(out));
  CHECK(spec_key.exit_code == 2);
  CHECK_THAT(spec_key.output,
             Contains("--predictors: 'kalman:use_gyro=maybe': key 'use_gyro': expected a boolean"));

  const auto hor =
      run_mtpsim("predict " + quoted(trace) + " --format nasrabadi --horizons 20,-5 -o " + quoted(out));
  CHECK(hor.exit_code == 2);
  CHECK_THAT(hor.output, Contains("--horizons '-5': must be in (0, 10000] ms"));

  const auto cut =
      run_mtpsim("predict " + quoted(trace) + " --format nasrabadi --jitter-cutoff-hz 45 -o " + quoted(out));
  CHECK(cut.exit_code == 2);
  CHECK_THAT(cut.output, Contains("--jitter-cutoff-hz '45': must be in [0, 45)"));

  const auto key =
      run_mtpsim("predict " + quoted(trace) + " --format nasrabadi --set 'end_sec=3' -o " + quoted(out));
  CHECK(key.exit_code == 1);
  CHECK_THAT(key.output, Contains("end_sec"));

  const auto fmt = run_mtpsim("predict " + quoted(trace) + " --format nasa -o " + quoted(out));
  CHECK(fmt.exit_code != 0);
  CHECK_THAT(fmt.output, Contains("--format"));
  CHECK_FALSE(std::filesystem::exists(out));

  // A folder mtpsim did not write is never replaced.
  std::filesystem::create_directories(out);
  mtp::test::write_text(out / "notes.txt", "mine");
  const std::string before = mtp::test::snapshot(out);
  const auto user = run_mtpsim("predict " + quoted(trace) + " --format nasrabadi -o " + quoted(out));
  CHECK(user.exit_code == 1);
  CHECK(mtp::test::snapshot(out) == before);
}

TEST_CASE(
    "mtpsim predict pools several files, with a table per file, and refuses a file in both --train and "
    "--test",
    "[app]") {
  mtp::test::ScratchDir dir("predict_pooled");
  std::filesystem::create_directories(dir.path() / "a");
  std::filesystem::create_directories(dir.path() / "b");
  const auto a = write_turn(dir.path() / "a"), b = write_turn(dir.path() / "b");
  const std::string args =
      " --format nasrabadi --horizons 50 --predictors none,constant_velocity:rate=reports";
  const auto r =
      run_mtpsim("predict " + quoted(a) + " " + quoted(b) + args + " -o " + quoted(dir.path() / "out"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("pooled over 2 files"));
  const auto pooled = read_csv(dir.path() / "out" / "predict_pooled.csv");
  REQUIRE(pooled.size() == 5);
  CHECK(pooled[0][4] == "rms_deg");
  CHECK(pooled[1][0] == "none");
  // Two copies of a 90 deg/s turn: holding errs by 90 deg/s × 50 ms at every instant of both.
  CHECK_THAT(std::stod(pooled[1][4]), Catch::Matchers::WithinRel(4.5, 1e-5));
  CHECK(read_csv(dir.path() / "out" / "predict.csv")[1][0] == "turn.csv");

  const auto out = dir.path() / "refused";
  const auto both = run_mtpsim("predict --train " + quoted(a) + "," + quoted(b) + " --test " + quoted(a) +
                               args + " -o " + quoted(out));
  CHECK(both.exit_code == 2);
  CHECK_THAT(both.output, Contains("is given to both --train and --test"));
  const auto half = run_mtpsim("predict --test " + quoted(a) + args + " -o " + quoted(out));
  CHECK(half.exit_code == 2);
  CHECK_THAT(half.output, Contains("--test needs --train"));
  const auto whole = run_mtpsim("predict --whole --train " + quoted(a) + " --test " + quoted(b) + args);
  CHECK(whole.exit_code == 2);
  CHECK_THAT(whole.output, Contains("--whole applies to trace files"));
  CHECK_FALSE(std::filesystem::exists(out));
}
