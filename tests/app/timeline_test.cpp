// End-to-end tests of `mtpsim run --timeline FILE [--timeline-window START,END]` (sim/app/timeline_file.h,
// sim/pipeline/timeline.h): the results are those of a run without it, the file is the same run to run and
// does not grow with the run's length, and a file mtpsim did not write, or a bad window, is refused.
// The format itself is checked by tests/app/check_timeline.py (registered in tests/CMakeLists.txt).
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "sim/pipeline/timeline.h"
#include "test_support.h"

using Catch::Matchers::Contains;
using mtp::test::quoted;
using mtp::test::read_text;
using mtp::test::run_mtpsim;
namespace fs = std::filesystem;

namespace {

fs::path example(const std::string& name) {
  return mtp::test::source_dir() / "experiments" / (name + ".toml");
}

// The quickstart example lasting `seconds` of simulated time (no file paths in it, so it runs anywhere).
fs::path quickstart_lasting(const fs::path& dir, const std::string& seconds) {
  std::string text = read_text(example("quickstart"));
  const std::string from = "duration_s = 10.0";
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), "duration_s = " + seconds);
  return mtp::test::write_text(dir / ("quickstart_" + seconds + ".toml"), text);
}

std::string run_args(const fs::path& cfg, const fs::path& out, const std::string& extra) {
  return "run " + quoted(cfg) + " -q -o " + quoted(out) + " " + extra;
}

}  // namespace

TEST_CASE("mtpsim run --timeline leaves the results as they are without it, and writes the same file twice",
          "[cli]") {
  const std::string name = GENERATE("quickstart", "late_warp", "beam_racing", "vsync_off", "prediction");
  mtp::test::ScratchDir dir("timeline_same_" + name);
  const fs::path d = dir.path();
  const auto plain = run_mtpsim(run_args(example(name), d / "plain", ""));
  REQUIRE(plain.exit_code == 0);
  for (const char* k : {"a", "b"}) {
    const auto r =
        run_mtpsim(run_args(example(name), d / k, "--timeline " + quoted(d / (std::string(k) + ".json"))));
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
  }
  for (const char* f : {"frames.csv", "bands.csv", "rows.csv", "summary.json"}) {
    INFO(name << ": " << f);
    CHECK(read_text(d / "a" / f) == read_text(d / "plain" / f));
  }
  CHECK(fs::file_size(d / "a.json") > 1000);
  CHECK(read_text(d / "a.json") == read_text(d / "b.json"));
  // Nothing left beside the file: its partial copy was linked into place and removed.
  for (const auto& e : fs::directory_iterator(d))
    CHECK(e.path().filename().string().find(".partial-") == std::string::npos);
}

TEST_CASE("The timeline's window holds the same events however long the run lasts", "[cli]") {
  mtp::test::ScratchDir dir("timeline_window");
  const fs::path d = dir.path();
  for (const char* s : {"10.0", "300.0"}) {
    const auto r = run_mtpsim(
        run_args(quickstart_lasting(d, s), d / (std::string("out") + s),
                 "--timeline " + quoted(d / (std::string(s) + ".json")) + " --timeline-window 2,2.05"));
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
  }
  const std::string short_run = read_text(d / "10.0.json"), long_run = read_text(d / "300.0.json");
  CHECK(short_run.size() < 20000);
  CHECK(short_run == long_run);
  const auto whole = run_mtpsim(
      run_args(quickstart_lasting(d, "10.0"), d / "whole", "--timeline " + quoted(d / "whole.json")));
  REQUIRE(whole.exit_code == 0);
  CHECK(fs::file_size(d / "whole.json") > 100 * short_run.size());
}

TEST_CASE(
    "mtpsim run --timeline refuses a file that is there, one inside the results folder, and a bad window",
    "[cli]") {
  mtp::test::ScratchDir dir("timeline_refused");
  const fs::path d = dir.path();
  const fs::path cfg = example("quickstart");
  const fs::path mine = mtp::test::write_text(d / "mine.json", "my notes\n");
  const auto exists = run_mtpsim(run_args(cfg, d / "out", "--timeline " + quoted(mine)));
  CHECK(exists.exit_code == 1);
  CHECK_THAT(exists.output, Contains("mine.json") && Contains("already there"));
  CHECK(read_text(mine) == "my notes\n");
  CHECK_FALSE(fs::exists(d / "out"));

  REQUIRE(run_mtpsim(run_args(cfg, d / "out", "")).exit_code == 0);
  const auto inside = run_mtpsim(run_args(cfg, d / "out", "--timeline " + quoted(d / "out" / "t.json")));
  CHECK(inside.exit_code == 1);
  CHECK_THAT(inside.output, Contains("inside the results folder"));
  CHECK_FALSE(fs::exists(d / "out" / "t.json"));

  const auto t = "--timeline " + quoted(d / "t.json");
  struct Bad {
    std::string window;
    int code;
    std::string says;
  };
  const Bad bad = GENERATE(Bad{"2,1", 2, "START must be before END"}, Bad{"1", 2, "expected START,END"},
                           Bad{"-1,2", 2, "expected START,END"}, Bad{"1e3,2e3", 2, "expected START,END"},
                           Bad{"20,30", 1, "starts at or after the run's end (10 s)"});
  const auto r = run_mtpsim(run_args(cfg, d / "w", t + " --timeline-window " + bad.window));
  INFO(r.output);
  CHECK(r.exit_code == bad.code);
  CHECK_THAT(r.output, Contains("--timeline-window '" + bad.window + "'") && Contains(bad.says));
  CHECK_FALSE(fs::exists(d / "t.json"));
  const auto alone = run_mtpsim(run_args(cfg, d / "w", "--timeline-window 1,2"));
  CHECK(alone.exit_code == 2);
  CHECK_THAT(alone.output, Contains("needs --timeline FILE"));
}

TEST_CASE("Timeline times are the ns clock printed as µs exactly", "[app]") {
  using mtp::sim::micros_text;
  CHECK(micros_text(0) == "0");
  CHECK(micros_text(1) == "0.001");
  CHECK(micros_text(1500) == "1.5");
  CHECK(micros_text(-1) == "-0.001");
  CHECK(micros_text(-12'340) == "-12.34");
  CHECK(micros_text(3'600'000'000'000'001) == "3600000000000.001");
  CHECK(micros_text(INT64_MIN) == "-9223372036854775.808");
  CHECK(micros_text(INT64_MAX) == "9223372036854775.807");
}
