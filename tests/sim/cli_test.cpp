// End-to-end tests of the mtpsim executable on the example experiments.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "test_support.h"

using Catch::Matchers::Contains;

namespace {
struct Run {
  int exit_code;
  std::string output;  // stdout and stderr
};
Run run_mtpsim(const std::string& args) {
  const std::string cmd = std::string(MTPSIM_BINARY_DIR) + "/sim/mtpsim " + args + " 2>&1";
  Run r{-1, {}};
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p);
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) r.output += buf.data();
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}
}  // namespace

TEST_CASE("mtpsim run on the quickstart example prints its table and writes its results", "[cli]") {
  mtp::test::ScratchDir dir("cli_quickstart");
  const auto cfg = mtp::test::source_dir() / "experiments" / "quickstart.toml";
  const Run r = run_mtpsim("run '" + cfg.string() + "' -o '" + (dir.path() / "out").string() + "'");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("MTP error [px]"));
  nlohmann::json s;
  std::ifstream(dir.path() / "out" / "summary.json") >> s;
  CHECK(s["program"] == "mtpsim");
  CHECK(s["experiment"] == "quickstart");
  CHECK(s["error_px"]["count"].get<int>() > 800);
  // 100 deg/s, 15 px/deg: the error is 1.5 px per ms of latency.
  CHECK(std::abs(s["error_px"]["mean"].get<double>() - 1.5 * s["latency_ms"]["mean"].get<double>()) < 1e-6);
  std::ifstream frames(dir.path() / "out" / "frames.csv");
  std::string header;
  std::getline(frames, header);
  CHECK_THAT(header, Contains("latency_ms"));
  CHECK(std::filesystem::exists(dir.path() / "out" / "rows.csv"));
}

TEST_CASE("mtpsim run with a bad config exits non-zero, names the problem and writes nothing", "[cli]") {
  mtp::test::ScratchDir dir("cli_bad");
  const auto cfg = dir.path() / "bad config.toml";
  std::ofstream(cfg) << "[experiment]\nduration_s = 1\n[display]\nrefresh_hz = \"fast\"\n";
  const Run r = run_mtpsim("run '" + cfg.string() + "' -o '" + (dir.path() / "out").string() + "'");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("bad config.toml:4:14: key 'display.refresh_hz': expected a number, got a string"));
  CHECK_FALSE(std::filesystem::exists(dir.path() / "out"));
  const Run missing = run_mtpsim("run '" + (dir.path() / "nope.toml").string() + "'");
  CHECK(missing.exit_code == 1);
  CHECK_THAT(missing.output, Contains("nope.toml: cannot open"));
}

TEST_CASE("mtpsim without a subcommand or with --help explains its usage", "[cli]") {
  CHECK(run_mtpsim("").exit_code != 0);
  const Run help = run_mtpsim("run --help");
  CHECK(help.exit_code == 0);
  CHECK_THAT(help.output, Contains("--output"));
}
