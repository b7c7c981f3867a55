// End-to-end tests of the mtpsim executable on the example experiments.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "render/image.h"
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
  CHECK(std::abs(s["error_angle_px"]["mean"].get<double>() - 1.5 * s["latency_ms"]["mean"].get<double>()) <
        1e-6);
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
  CHECK_THAT(r.output,
             Contains("bad config.toml:4:14: key 'display.refresh_hz': expected a number, got a string"));
  CHECK_FALSE(std::filesystem::exists(dir.path() / "out"));
  const Run missing = run_mtpsim("run " + quoted(dir.path() / "nope.toml"));
  CHECK(missing.exit_code == 1);
  CHECK_THAT(missing.output, Contains("nope.toml: cannot open"));
}

TEST_CASE("mtpsim without a subcommand or with --help explains its usage", "[cli]") {
  CHECK(run_mtpsim("").exit_code == 2);  // a usage error: tests/app/cli_usage_test.cpp
  const Run help = run_mtpsim("run --help");
  CHECK(help.exit_code == 0);
  CHECK_THAT(help.output, Contains("--output"));
}

// Every example in experiments/ runs through the CLI in tests/app/golden_test.cpp, against its golden.

// mtpsim run -q, held past the time a run shows progress: tests/app/cli_quiet_test.cpp.

// Never delete or overwrite what mtpsim did not write (sim/app/output_paths.h). Each case asserts the user's
// files are intact, byte for byte, and that nothing was written.
namespace {
namespace fs = std::filesystem;
const char* kShortRun = "[experiment]\nduration_s = 0.5\nwarmup_s = 0.1\n";
}  // namespace

TEST_CASE("mtpsim run refuses an output folder that holds the user's files and leaves them intact", "[cli]") {
  mtp::test::ScratchDir dir("cli_userdata");
  mtp::test::write_text(dir.path() / "x.toml", kShortRun);
  fs::create_directories(dir.path() / "mydata");
  mtp::test::write_text(dir.path() / "mydata" / "results.xlsx", "precious");
  const std::string before = mtp::test::snapshot(dir.path());
  const Run r = run_mtpsim("run " + quoted(dir.path() / "x.toml") + " -o " + quoted(dir.path() / "mydata"));
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("mydata' is a folder that mtpsim did not write") && Contains("results.xlsx"));
  CHECK_THAT(r.output, !Contains("simulated in"));  // refused before any work
  CHECK(mtp::test::snapshot(dir.path()) == before);
}

TEST_CASE("mtpsim run refuses an existing file, the working folder and the config's folder as output",
          "[cli]") {
  mtp::test::ScratchDir dir("cli_refuse");
  mtp::test::write_text(dir.path() / "x.toml", kShortRun);
  mtp::test::write_text(dir.path() / "thesis.txt", "chapter 1");
  const std::string before = mtp::test::snapshot(dir.path());
  const std::string cfg = quoted(dir.path() / "x.toml");
  for (const std::string& out :
       std::vector<std::string>{"thesis.txt", "\"$PWD\"", ".", "./", quoted(dir.path())}) {
    const Run r = mtp::test::run_mtpsim_in(dir.path(), "run " + cfg + " -o " + out);
    INFO(out << ": " << r.output);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output, Contains("mtpsim replaces only its own results") || Contains("input of this run"));
    CHECK(mtp::test::snapshot(dir.path()) == before);
  }
}

TEST_CASE("An experiment name is a name, not a path", "[cli]") {
  mtp::test::ScratchDir dir("cli_name");
  fs::create_directories(dir.path() / "work" / "results");
  fs::create_directories(dir.path() / "victim");
  mtp::test::write_text(dir.path() / "victim" / "data.bin", "keep");
  const std::string before = mtp::test::snapshot(dir.path());
  const std::string name = GENERATE(as<std::string>{}, "../victim", "../../victim", "/abs/dir", "a/b", "..",
                                    ".hidden", "back\\\\slash");
  mtp::test::write_text(dir.path() / "work" / "x.toml", std::string(kShortRun) + "name = \"" + name + "\"\n");
  const std::string snap = mtp::test::snapshot(dir.path());
  const Run r = mtp::test::run_mtpsim_in(dir.path() / "work", "run x.toml");
  INFO(name << ": " << r.output);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("x.toml:4:8: key 'experiment.name'") && Contains("must be a plain name"));
  CHECK(mtp::test::snapshot(dir.path()) == snap);
  CHECK(mtp::test::read_text(dir.path() / "victim" / "data.bin") == "keep");
  CHECK_THAT(before, Contains("data.bin = keep"));
}

TEST_CASE("mtpsim run replaces its own earlier results but not a folder a user added to", "[cli]") {
  mtp::test::ScratchDir dir("cli_rerun");
  mtp::test::write_text(dir.path() / "x.toml", kShortRun);
  const std::string cmd = "run -q " + quoted(dir.path() / "x.toml") + " -o " + quoted(dir.path() / "out");
  REQUIRE(run_mtpsim(cmd).exit_code == 0);
  const Run again = run_mtpsim(cmd);
  INFO(again.output);
  CHECK(again.exit_code == 0);
  CHECK(again.output.empty());  // -q: nothing on success
  nlohmann::json s;
  std::ifstream(dir.path() / "out" / "summary.json") >> s;
  CHECK(s["files"] == nlohmann::json::array({"frames.csv", "bands.csv", "rows.csv", "summary.json"}));
  mtp::test::write_text(dir.path() / "out" / "plot.png", "mine");
  const std::string before = mtp::test::snapshot(dir.path());
  const Run refused = run_mtpsim(cmd);
  CHECK(refused.exit_code == 1);
  CHECK_THAT(refused.output, Contains("also holds files mtpsim did not write: plot.png"));
  CHECK(mtp::test::snapshot(dir.path()) == before);
}

TEST_CASE("An unwritable output location is refused before the simulation starts", "[cli]") {
  mtp::test::ScratchDir dir("cli_unwritable");
  // An hour of simulation: the refusal must come first, not after it.
  mtp::test::write_text(dir.path() / "x.toml", "[experiment]\nduration_s = 3600\n");
  const Run r = run_mtpsim("run " + quoted(dir.path() / "x.toml") + " -o /proc/mtpsim-x");
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("'/proc/mtpsim-x': cannot write results there") && !Contains("partial") &&
                           !Contains("simulated in"));
}

TEST_CASE("The seed option takes one decimal range, the TOML's, and nothing else", "[cli]") {
  mtp::test::ScratchDir dir("cli_seed");
  mtp::test::write_text(dir.path() / "x.toml", kShortRun);
  const std::string cfg = quoted(dir.path() / "x.toml");
  for (const char* bad :
       {"-1", "18446744073709551615", "9223372036854775808", "0x10", "1e3", "abc", "+5", "''"}) {
    const Run r = run_mtpsim("run " + cfg + " -o " + quoted(dir.path() / "o") + " --seed " + bad);
    INFO(bad << ": " << r.output);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.output, Contains("a seed is a decimal integer in [0, 9223372036854775807]"));
    CHECK_FALSE(fs::exists(dir.path() / "o"));
  }
  const Run ok = run_mtpsim("run -q " + cfg + " -o " + quoted(dir.path() / "o") + " --seed 010");
  REQUIRE(ok.exit_code == 0);
  nlohmann::json s;
  std::ifstream(dir.path() / "o" / "summary.json") >> s;
  CHECK(s["seed"] == 10);  // decimal, not octal
  const Run max =
      run_mtpsim("run -q " + cfg + " -o " + quoted(dir.path() / "o") + " --seed 9223372036854775807");
  CHECK(max.exit_code == 0);
}

TEST_CASE("A run that measures nothing reports no statistics, exits non-zero and writes nothing", "[cli]") {
  mtp::test::ScratchDir dir("cli_empty");
  mtp::test::write_text(dir.path() / "x.toml",
                        "[experiment]\nduration_s = 0.5\n[app]\nrender_time_ms = 1e6\n");
  const std::string cfg = quoted(dir.path() / "x.toml");
  const Run r = run_mtpsim("run " + cfg + " -o " + quoted(dir.path() / "o"));
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("nothing was measured: no frame reached the display") &&
                           Contains("no results written (--allow-empty writes them"));
  CHECK_THAT(r.output,
             Contains("the run lasts 0.5 s with a warm-up of 0.2 s") && !Contains("MTP error [px]"));
  CHECK_FALSE(fs::exists(dir.path() / "o"));
  const Run allowed = run_mtpsim("run --allow-empty " + cfg + " -o " + quoted(dir.path() / "o"));
  INFO(allowed.output);
  REQUIRE(allowed.exit_code == 0);
  CHECK_THAT(allowed.output, Contains("no statistics: no frame reached the display"));
  nlohmann::json s;
  std::ifstream(dir.path() / "o" / "summary.json") >> s;
  CHECK(s["error_px"]["count"] == 0);
  CHECK(s["error_px"]["mean"].is_null());
  CHECK(s["latency_ms"]["p99"].is_null());
  CHECK_THAT(s["no_statistics"].get<std::string>(), Contains("no frame reached the display"));
}

TEST_CASE("Non-regular files are refused as configs, naming what they are", "[cli]") {
  mtp::test::ScratchDir dir("cli_nonregular");
  const Run d = run_mtpsim("run " + quoted(dir.path()) + " -o " + quoted(dir.path() / "o"));
  CHECK(d.exit_code == 1);
  CHECK_THAT(d.output, Contains("the experiment file is a directory"));
  const Run z = run_mtpsim("run /dev/zero -o " + quoted(dir.path() / "o"));
  CHECK(z.exit_code == 1);
  CHECK_THAT(z.output, Contains("/dev/zero: the experiment file is a character device, not a regular file"));
}

TEST_CASE("An IMU rate too low to simulate is an error at its key", "[cli]") {
  mtp::test::ScratchDir dir("cli_rate");
  mtp::test::write_text(
      dir.path() / "x.toml",
      "[experiment]\nduration_s = 0.5\n[tracker]\nkind = \"imu_fusion\"\n[tracker.imu]\nrate_hz = 1e-9\n");
  const Run r = run_mtpsim("run " + quoted(dir.path() / "x.toml") + " -o " + quoted(dir.path() / "o"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(
      r.output,
      Contains(
          "x.toml:6:11: key 'tracker.imu.rate_hz': value 1e-09 is out of range: must be in [1, 100000]"));
}

TEST_CASE("The same experiment from a relative and an absolute config path gives byte-identical results",
          "[cli]") {
  mtp::test::ScratchDir dir("cli_paths");
  fs::create_directories(dir.path() / "exp" / "data");
  fs::copy_file(mtp::test::source_dir() / "tests/data/traces/nasrabadi_ok.csv",
                dir.path() / "exp/data/t.csv");
  mtp::test::write_text(dir.path() / "exp" / "e.toml",
                        "[experiment]\nduration_s = 0.1\nwarmup_s = 0.02\n[motion]\nkind = \"trace\"\n"
                        "format = \"nasrabadi\"\npath = \"data/t.csv\"\non_too_short = \"hold\"\n");
  const Run rel = mtp::test::run_mtpsim_in(dir.path(), "run -q exp/e.toml -o rel");
  INFO(rel.output);
  REQUIRE(rel.exit_code == 0);
  const Run abs =
      run_mtpsim("run -q " + quoted(dir.path() / "exp" / "e.toml") + " -o " + quoted(dir.path() / "abs"));
  REQUIRE(abs.exit_code == 0);
  const Run inside = mtp::test::run_mtpsim_in(dir.path() / "exp", "run -q ./e.toml -o ../inside");
  REQUIRE(inside.exit_code == 0);
  CHECK(mtp::test::snapshot(dir.path() / "rel") == mtp::test::snapshot(dir.path() / "abs"));
  CHECK(mtp::test::snapshot(dir.path() / "rel") == mtp::test::snapshot(dir.path() / "inside"));
  CHECK_THAT(mtp::test::read_text(dir.path() / "rel" / "summary.json"), Contains("\"file\": \"data/t.csv\""));
}

TEST_CASE("mtpsim check validates a config and the files it reads without running or writing", "[cli]") {
  mtp::test::ScratchDir dir("cli_check");
  const Run ok = mtp::test::run_mtpsim_in(
      dir.path(), "check " + quoted(mtp::test::source_dir() / "experiments/quickstart.toml"));
  INFO(ok.output);
  CHECK(ok.exit_code == 0);
  CHECK_THAT(ok.output, Contains("quickstart.toml: ok: experiment 'quickstart'"));
  CHECK(fs::is_empty(dir.path()));  // no results folder
  mtp::test::write_text(dir.path() / "bad.toml",
                        "[motion]\nkind = \"trace\"\nformat = \"nasrabadi\"\npath = \"nope.csv\"\n");
  const Run bad = run_mtpsim("check " + quoted(dir.path() / "bad.toml"));
  CHECK(bad.exit_code == 1);
  CHECK_THAT(bad.output, Contains("bad.toml:4:8: key 'motion.path'") && Contains("nope.csv: cannot open"));
}

TEST_CASE("mtpsim check loads a [scene]'s files and names the scene, or the file that is wrong", "[cli]") {
  mtp::test::ScratchDir dir("cli_check_scene");
  fs::create_directories(dir.path() / "cfg" / "assets");
  mtp::test::write_text(dir.path() / "cfg" / "assets" / "t.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  mtp::render::write_image(dir.path() / "cfg" / "assets" / "sky.png", mtp::render::ColorImage(64, 32));
  const std::string scene =
      "[scene]\npreset = \"benchmark\"\nstacks = 50\n[[scene.mesh]]\npath = \"assets/t.obj\"\n"
      "translation = [0, 0, -3]\n[scene.photosphere]\npath = \"assets/sky.png\"\n";
  mtp::test::write_text(dir.path() / "cfg" / "exp.toml", scene);
  // Run from another folder: the paths are the config's.
  const Run ok = mtp::test::run_mtpsim_in(dir.path(), "check " + quoted(dir.path() / "cfg" / "exp.toml"));
  INFO(ok.output);
  CHECK(ok.exit_code == 0);
  CHECK_THAT(ok.output,
             Contains("; scene: 2 objects, 10001 triangles, 1 light, photosphere equirect 64 x 32"));
  fs::remove(dir.path() / "cfg" / "assets" / "sky.png");
  const Run bad = mtp::test::run_mtpsim_in(dir.path(), "check " + quoted(dir.path() / "cfg" / "exp.toml"));
  CHECK(bad.exit_code == 1);
  CHECK_THAT(bad.output,
             Contains("exp.toml:8:8: key 'scene.photosphere.path'") &&
                 Contains((dir.path() / "cfg" / "assets" / "sky.png").string() + ": no such file"));
}

TEST_CASE("mtpsim run with a captured headset as the tracker runs end to end at the capture's times",
          "[app]") {
  const auto cap = mtp::test::shared_file("traces/public/libsurvive-extras-data/tests/vive_cal.pcap.gz");
  if (!cap) return;
  mtp::test::ScratchDir dir("cli_capture");
  fs::create_directories(dir.path() / "cfg");
  fs::create_directories(dir.path() / "data");
  fs::create_symlink(*cap, dir.path() / "data" / "vive.pcap.gz");
  // The sidecar naming the capture's devices (the HMD is 28de:2000 on bus 1, device 62).
  fs::create_symlink(cap->string() + ".usbdevs", dir.path() / "data" / "vive.pcap.gz.usbdevs");
  // The capture path is relative to the config file.
  mtp::test::write_text(
      dir.path() / "cfg" / "exp.toml",
      "[experiment]\nduration_s = 20\n[motion]\nkind = \"constant_turn\"\nspeed_deg_s = 0\n[tracker]\nkind = "
      "\"capture\"\ncapture = \"../data/vive.pcap.gz\"\n");
  const Run r =
      run_mtpsim("run " + quoted(dir.path() / "cfg" / "exp.toml") + " -o " + quoted(dir.path() / "out"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  nlohmann::json s;
  std::ifstream(dir.path() / "out" / "summary.json") >> s;
  CHECK(s["stages"]["tracker"]["kind"] == "capture");
  // 20 s of the 22.356 s capture's 22 075 samples at ~987 Hz.
  const auto reports = s["stages"]["tracker"]["reports"].get<std::int64_t>();
  CHECK(reports > 19000);
  CHECK(reports < 22075);
  CHECK(s["measured_refreshes"].get<int>() > 1700);
  // Arrivals are the capture's host times, not the sensor's: the tracking span is the USB transport's
  // (measured mean 0.55 ms), where a recorded trace's would be 0.
  const double tracking_ms = s["latency_spans_ms"]["tracking"]["mean"].get<double>();
  CHECK(tracking_ms > 0.1);
  CHECK(tracking_ms < 5.0);
  // The capture is an input: the results may not go into its (real) folder.
  const Run into =
      run_mtpsim("run " + quoted(dir.path() / "cfg" / "exp.toml") + " -o " + quoted(cap->parent_path()));
  CHECK(into.exit_code != 0);
  CHECK_THAT(into.output, Contains("holds an input of this run") && Contains("vive.pcap.gz"));
}
