// Sharded sweeps: --shard K/N runs a deterministic share of the points, mtpsim merge combines the shards'
// databases into the statistics of the whole sweep run at once, duplicating nothing, and refuses another
// sweep's; the same through GNU parallel where it is installed.
#include <catch2/catch.hpp>

#include <cstdlib>

#include "test_support.h"

using Catch::Matchers::Contains;
using mtp::test::quoted;
using mtp::test::run_mtpsim;
namespace fs = std::filesystem;

namespace {

fs::path write_sweep(const fs::path& dir, const std::string& name, const std::string& axis) {
  return mtp::test::write_text(
      dir / (name + ".toml"),
      "[experiment]\nduration_s = 0.5\nwarmup_s = 0.1\n[motion]\nkind = \"constant_turn\"\n"
      "speed_deg_s = 100.0\n[display]\nscanout = \"rolling\"\n[app]\nrender_time_ms = 10.0\n"
      "[render_cost]\nkind = \"normal\"\nsd_ms = 3.0\n[sweep]\nseeds = [1, 2]\n[sweep.axes]\n"
      "\"display.refresh_hz\" = [60.0, 72.0, 90.0, 120.0]\n" +
          axis);
}

std::string csv_of_merge(const fs::path& dir, const std::string& name, const std::vector<fs::path>& dbs) {
  std::string args = "merge " + quoted(dir / (name + ".sqlite"));
  for (const auto& d : dbs) args += " " + quoted(d);
  const auto r = run_mtpsim(args + " --csv " + quoted(dir / (name + ".csv")));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  return mtp::test::read_text(dir / (name + ".csv"));
}

}  // namespace

TEST_CASE("Shards of a sweep merged give the statistics of the whole sweep, and merging again adds nothing",
          "[cli]") {
  mtp::test::ScratchDir dir("sweep_shards");
  const auto cfg = write_sweep(dir.path(), "sh", "\"app.render_time_ms\" = [6.0, 10.0]\n");
  REQUIRE(run_mtpsim("sweep " + quoted(cfg) + " -q -o " + quoted(dir.path() / "whole")).exit_code == 0);
  std::vector<fs::path> dbs;
  std::size_t points = 0;
  for (int k = 0; k < 3; ++k) {
    const fs::path out = dir.path() / ("shard" + std::to_string(k));
    const auto r =
        run_mtpsim("sweep " + quoted(cfg) + " --shard " + std::to_string(k) + "/3 -o " + quoted(out));
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    // Points k, k + 3, ... of the 8, both seeds of each.
    std::size_t mine = 0;
    for (int p = 0; p < 8; ++p) {
      const bool here = fs::exists(out / "points" / ("000" + std::to_string(p) + "-seed2"));
      CHECK(here == (p % 3 == k));
      mine += here;
    }
    points += mine;
    dbs.push_back(out / "sweep.sqlite");
  }
  CHECK(points == 8);
  const std::string whole = mtp::test::read_text(dir.path() / "whole" / "sweep.csv");
  CHECK(csv_of_merge(dir.path(), "merged", dbs) == whole);
  // Overlapping inputs (a shard twice, the whole sweep beside its shards) duplicate nothing.
  CHECK(csv_of_merge(dir.path(), "overlap",
                     {dbs[0], dbs[1], dbs[0], dir.path() / "whole" / "sweep.sqlite", dbs[2]}) == whole);
  // Merging into an earlier merge: the same runs.
  const auto again = run_mtpsim("merge " + quoted(dir.path() / "merged.sqlite") + " " + quoted(dbs[1]));
  CHECK(again.exit_code == 0);
  CHECK_THAT(again.output, Contains("16 runs in"));
  // A partial merge is missing points, not wrong about them.
  const std::string part = csv_of_merge(dir.path(), "part", {dbs[0]});
  CHECK(part.size() < whole.size());
  CHECK(whole.find(part.substr(part.find('\n') + 1, 40)) != std::string::npos);
}

TEST_CASE("mtpsim merge refuses a shard of another sweep, naming both, and never replaces a user's file",
          "[cli]") {
  mtp::test::ScratchDir dir("sweep_merge_bad");
  const auto a = write_sweep(dir.path(), "a", "");
  const auto b = write_sweep(dir.path(), "b", "\"app.render_time_ms\" = [6.0]\n");
  REQUIRE(run_mtpsim("sweep " + quoted(a) + " -q --shard 0/2 -o " + quoted(dir.path() / "a0")).exit_code ==
          0);
  REQUIRE(run_mtpsim("sweep " + quoted(b) + " -q --shard 1/2 -o " + quoted(dir.path() / "b1")).exit_code ==
          0);
  const auto r = run_mtpsim("merge " + quoted(dir.path() / "m.sqlite") + " " +
                            quoted(dir.path() / "a0" / "sweep.sqlite") + " " +
                            quoted(dir.path() / "b1" / "sweep.sqlite"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("b1/sweep.sqlite is of another sweep (") &&
                           Contains("b.toml, config hash ") && Contains("a.toml, config hash ") &&
                           Contains("shards of different sweeps are not merged"));
  CHECK_FALSE(fs::exists(dir.path() / "m.sqlite"));
  mtp::test::write_text(dir.path() / "mine.sqlite", "my data");
  const auto user = run_mtpsim("merge " + quoted(dir.path() / "mine.sqlite") + " " +
                               quoted(dir.path() / "a0" / "sweep.sqlite"));
  CHECK(user.exit_code == 1);
  CHECK(mtp::test::read_text(dir.path() / "mine.sqlite") == "my data");
}

TEST_CASE("Shards run by GNU parallel and merged equal the sweep run on one machine", "[cli]") {
  if (std::system("command -v parallel > /dev/null 2>&1") != 0) {
    WARN("skipped: GNU parallel is not installed (apt-get install parallel; scripts/install-deps.sh does)");
    return;
  }
  mtp::test::ScratchDir dir("sweep_parallel");
  const auto cfg = write_sweep(dir.path(), "par", "\"app.render_time_ms\" = [6.0, 10.0]\n");
  REQUIRE(run_mtpsim("sweep " + quoted(cfg) + " -q -o " + quoted(dir.path() / "whole")).exit_code == 0);
  const fs::path exe = fs::path(MTPSIM_BINARY_DIR) / "sim" / "mtpsim";
  const std::string cmd = "cd " + quoted(dir.path()) + " && parallel --will-cite --halt now,fail=1 " +
                          quoted(exe) + " sweep " + quoted(cfg) +
                          " -q -j 1 --shard {}/4 -o shard{} ::: 0 1 2 3 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  std::vector<fs::path> dbs;
  for (int k = 0; k < 4; ++k) dbs.push_back(dir.path() / ("shard" + std::to_string(k)) / "sweep.sqlite");
  CHECK(csv_of_merge(dir.path(), "merged", dbs) == mtp::test::read_text(dir.path() / "whole" / "sweep.csv"));
}
