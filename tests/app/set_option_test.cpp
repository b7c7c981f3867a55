// `--set table.key=VALUE` on run, check and predict: the same results as the file edited, its values
// in summary.json's config, one syntax (predict's short form an alias).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>

#include <nlohmann/json.hpp>

#include "test_support.h"

using Catch::Matchers::Contains;
using mtp::test::quoted;
using mtp::test::run_mtpsim;

namespace {

nlohmann::json summary_of(const std::filesystem::path& dir) {
  return nlohmann::json::parse(mtp::test::read_text(dir / "summary.json"));
}

}  // namespace

TEST_CASE("mtpsim run --set gives the results of the file with that value written in it", "[cli]") {
  mtp::test::ScratchDir dir("set_run");
  const auto cfg = mtp::test::source_dir() / "experiments" / "quickstart.toml";
  std::string text = mtp::test::read_text(cfg);
  text = std::regex_replace(text, std::regex("refresh_hz = 90.0"), "refresh_hz = 120.0");
  text = std::regex_replace(text, std::regex("duration_s = 10.0"), "duration_s = 2.0");
  const auto edited = mtp::test::write_text(dir.path() / "quickstart.toml", text);
  const auto a = run_mtpsim("run " + quoted(edited) + " -q -o " + quoted(dir.path() / "edited"));
  const auto b =
      run_mtpsim("run " + quoted(cfg) + " --set display.refresh_hz=120.0 --set experiment.duration_s=2.0" +
                 " -q -o " + quoted(dir.path() / "set"));
  REQUIRE(a.exit_code == 0);
  REQUIRE(b.exit_code == 0);
  for (const char* f : {"summary.json", "frames.csv", "rows.csv", "bands.csv"})
    CHECK(mtp::test::read_text(dir.path() / "edited" / f) == mtp::test::read_text(dir.path() / "set" / f));
  const auto s = summary_of(dir.path() / "set");
  CHECK(s["config"]["display"]["refresh_hz"] == 120.0);
  CHECK(s["config"]["experiment"]["duration_s"] == 2.0);
  // 120 Hz: a shorter refresh than the file's 90 Hz, so less latency.
  const auto base = run_mtpsim("run " + quoted(cfg) + " --set experiment.duration_s=2.0 -q -o " +
                               quoted(dir.path() / "base"));
  REQUIRE(base.exit_code == 0);
  CHECK(summary_of(dir.path() / "base")["latency_ms"]["mean"].get<double>() >
        s["latency_ms"]["mean"].get<double>() + 1.0);
}

TEST_CASE("A bad --set on run or check exits 1 naming --set table.key and writes nothing", "[cli]") {
  mtp::test::ScratchDir dir("set_bad");
  const auto cfg = mtp::test::source_dir() / "experiments" / "quickstart.toml";
  const auto r =
      run_mtpsim("run " + quoted(cfg) + " --set display.refresh_hz=0 -o " + quoted(dir.path() / "o"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output,
             Contains("--set display.refresh_hz: key 'display.refresh_hz': value 0 is out of range"));
  CHECK_FALSE(std::filesystem::exists(dir.path() / "o"));
  const auto c = run_mtpsim("check " + quoted(cfg) + " --set 'display.scanout=\"sideways\"'");
  CHECK(c.exit_code == 1);
  CHECK_THAT(c.output, Contains("--set display.scanout: key 'display.scanout': \"sideways\" is not one of"));
}

TEST_CASE("A --set path resolves from the working directory, the file's paths from the file's folder",
          "[cli]") {
  mtp::test::ScratchDir dir("set_path");
  const auto cfg = mtp::test::source_dir() / "experiments" / "raster_cost.toml";
  // The file names raster_cost_model.json beside itself; from the working directory (dir) it is absent.
  const auto here = mtp::test::run_mtpsim_in(
      dir.path(), "check " + quoted(cfg) + " --set 'render_cost.path=\"raster_cost_model.json\"'");
  CHECK(here.exit_code == 1);
  CHECK_THAT(here.output, Contains("--set render_cost.path"));
  std::filesystem::copy_file(mtp::test::source_dir() / "experiments" / "raster_cost_model.json",
                             dir.path() / "raster_cost_model.json");
  const auto copied = mtp::test::run_mtpsim_in(
      dir.path(), "check " + quoted(cfg) + " --set 'render_cost.path=\"raster_cost_model.json\"'");
  INFO(copied.output);
  CHECK(copied.exit_code == 0);
  CHECK(mtp::test::run_mtpsim_in(dir.path(), "check " + quoted(cfg)).exit_code == 0);
}

TEST_CASE("mtpsim predict takes --set motion.KEY=VALUE, and KEY=VALUE alone as its short form", "[cli]") {
  mtp::test::ScratchDir dir("set_predict");
  const auto trace = dir.path() / "turn.csv";
  {
    std::ofstream out(trace);
    for (int i = 0; i <= 250; ++i) {
      const double t = 0.016 * i, angle = 90.0 * t * (3.14159265358979323846 / 180.0);
      char line[200];
      std::snprintf(line, sizeof line, "%.3f,0,%.12f,0,%.12f,%.12f,0,%.12f\n", t, std::sin(angle / 2),
                    std::cos(angle / 2), std::sin(angle), std::cos(angle));
      out << line;
    }
  }
  const std::string common =
      "predict " + quoted(trace) + " --format nasrabadi --horizons 20 --predictors none ";
  const auto lng = run_mtpsim(common + "--set motion.end_s=3 -o " + quoted(dir.path() / "long"));
  const auto shrt = run_mtpsim(common + "--set end_s=3 -o " + quoted(dir.path() / "short"));
  const auto whole = run_mtpsim(common + "-o " + quoted(dir.path() / "whole"));
  INFO(lng.output);
  REQUIRE(lng.exit_code == 0);
  REQUIRE(shrt.exit_code == 0);
  REQUIRE(whole.exit_code == 0);
  CHECK(mtp::test::read_text(dir.path() / "long" / "predict.csv") ==
        mtp::test::read_text(dir.path() / "short" / "predict.csv"));
  CHECK(mtp::test::read_text(dir.path() / "long" / "predict.csv") !=
        mtp::test::read_text(dir.path() / "whole" / "predict.csv"));
  const auto bad = run_mtpsim(common + "--set motion.end_s=\\\"3\\\" -o " + quoted(dir.path() / "bad"));
  CHECK(bad.exit_code == 1);
  CHECK_THAT(bad.output, Contains("--set motion.end_s: key 'motion.end_s': expected a number"));
  const auto kind = run_mtpsim(common + "--set 'motion.kind=\"sinusoid\"' -o " + quoted(dir.path() / "bad"));
  CHECK(kind.exit_code == 1);
  CHECK_THAT(kind.output, Contains("--set motion.kind: mtpsim predict sets it"));
}
