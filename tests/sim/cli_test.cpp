// End-to-end tests of the mtpsim executable on the example experiments.
#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "test_support.h"

using Catch::Matchers::Contains;

using mtp::test::quoted;
using mtp::test::run_mtpsim;
using Run = mtp::test::CliRun;

TEST_CASE("mtpsim run on the quickstart example prints its table and writes its results", "[cli]") {
  mtp::test::ScratchDir dir("cli_quickstart");
  const auto cfg = mtp::test::source_dir() / "experiments" / "quickstart.toml";
  const Run r = run_mtpsim("run " + quoted(cfg) + " -o " + quoted(dir.path() / "out"));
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
  const Run r = run_mtpsim("run " + quoted(cfg) + " -o " + quoted(dir.path() / "out"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("bad config.toml:4:14: key 'display.refresh_hz': expected a number, got a string"));
  CHECK_FALSE(std::filesystem::exists(dir.path() / "out"));
  const Run missing = run_mtpsim("run " + quoted(dir.path() / "nope.toml"));
  CHECK(missing.exit_code == 1);
  CHECK_THAT(missing.output, Contains("nope.toml: cannot open"));
}

TEST_CASE("mtpsim without a subcommand or with --help explains its usage", "[cli]") {
  CHECK(run_mtpsim("").exit_code != 0);
  const Run help = run_mtpsim("run --help");
  CHECK(help.exit_code == 0);
  CHECK_THAT(help.output, Contains("--output"));
}

TEST_CASE("Every example in experiments/ runs through the CLI and writes its summary", "[cli]") {
  namespace fs = std::filesystem;
  std::vector<fs::path> examples;
  for (const auto& e : fs::directory_iterator(mtp::test::source_dir() / "experiments"))
    if (e.path().extension() == ".toml") examples.push_back(e.path());
  std::sort(examples.begin(), examples.end());
  REQUIRE(examples.size() >= 8);
  mtp::test::ScratchDir dir("cli_examples");
  for (const fs::path& ex : examples) {
    // Examples that replay shared recordings need ../shared beside the checkout.
    std::ifstream in(ex);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.find("shared/traces/public") != std::string::npos &&
        !mtp::test::shared_file("traces/public/README.md"))
      continue;
    const fs::path out = dir.path() / ex.stem();
    const Run r = run_mtpsim("run -q " + quoted(ex) + " -o " + quoted(out));
    INFO(ex.filename().string() << ": " << r.output);
    CHECK(r.exit_code == 0);
    nlohmann::json s;
    std::ifstream(out / "summary.json") >> s;
    CHECK(s["error_px"]["count"].get<int>() > 0);
  }
}
