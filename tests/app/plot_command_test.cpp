// End-to-end tests of `mtpsim plot RESULTS_DIR` and `run --plot` where no plot can be drawn
// (sim/app/plot_results.h): a folder mtpsim did not write is refused and left as it was; when drawing
// fails (here: no script), plot fails leaving the folder as it was, and run --plot says so and succeeds.
// The plots themselves are checked by tests/app/check_plots.py (registered in tests/CMakeLists.txt).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "test_support.h"

using Catch::Matchers::Contains;
using mtp::test::quoted;
using mtp::test::run_mtpsim;
namespace fs = std::filesystem;

namespace {

// Sets an environment variable for the scope (run_mtpsim's shell inherits it), restoring the old value.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_)
      ::setenv(name_, old_->c_str(), 1);
    else
      ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

fs::path quickstart() {
  return mtp::test::source_dir() / "experiments" / "quickstart.toml";
}

}  // namespace

TEST_CASE("mtpsim plot refuses a folder mtpsim did not write, and leaves it as it was", "[cli]") {
  mtp::test::ScratchDir dir("plot_foreign");
  const fs::path mine = dir.path() / "mine";
  fs::create_directories(mine);
  mtp::test::write_text(mine / "notes.txt", "mine\n");
  mtp::test::write_text(mine / "summary.json", "{\"program\": \"other\"}\n");
  const std::string before = mtp::test::snapshot(mine);
  const auto r = run_mtpsim("plot " + quoted(mine));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output,
             Contains("mtpsim: error: '" + mine.string() + "' is a folder that mtpsim did not write"));
  CHECK(mtp::test::snapshot(mine) == before);
  const auto absent = run_mtpsim("plot " + quoted(dir.path() / "absent"));
  CHECK(absent.exit_code == 1);
  CHECK_THAT(absent.output, Contains("no such results folder"));
  CHECK(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()) == 1);  // no staging left
}

TEST_CASE(
    "mtpsim plot without its script fails and leaves the folder as it was, and run --plot still succeeds",
    "[cli]") {
  mtp::test::ScratchDir dir("plot_no_script");
  ScopedEnv scripts("MTPSIM_SCRIPTS_DIR", (dir.path() / "none").string());
  const fs::path out = dir.path() / "out";
  REQUIRE(run_mtpsim("run " + quoted(quickstart()) + " -q -o " + quoted(out)).exit_code == 0);
  const std::string before = mtp::test::snapshot(out);
  const auto r = run_mtpsim("plot " + quoted(out));
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("plot_results.py not found (set MTPSIM_SCRIPTS_DIR)"));
  CHECK(mtp::test::snapshot(out) == before);

  const fs::path out2 = dir.path() / "out2";
  const auto with_plot = run_mtpsim("run " + quoted(quickstart()) + " -o " + quoted(out2) + " --plot");
  INFO(with_plot.output);
  CHECK(with_plot.exit_code == 0);
  CHECK_THAT(with_plot.output, Contains("mtpsim: run: ") && Contains("plot_results.py not found"));
  CHECK(mtp::test::read_text(out2 / "summary.json")
            .find("\"files\": [\n    \"frames.csv\",\n    \"bands.csv\",\n    \"rows.csv\",\n    "
                  "\"summary.json\"\n  ]") != std::string::npos);
  std::vector<std::string> beside;
  for (const auto& e : fs::directory_iterator(dir.path())) beside.push_back(e.path().filename().string());
  std::sort(beside.begin(), beside.end());
  CHECK(beside == std::vector<std::string>{"out", "out2"});  // no staging folder left
}
