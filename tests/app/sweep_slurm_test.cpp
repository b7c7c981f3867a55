// A sweep submitted to Slurm as a job array: a private single-node Slurm on localhost
// (scripts/slurm-local.sh), `sbatch --wait --array=0-2 scripts/slurm-sweep.sbatch`, then mtpsim merge:
// the statistics equal the same sweep run locally. Skipped with a message where Slurm or munge is
// absent or the test does not run as root, unless $MTPSIM_REQUIRE_SLURM is set (CI), where it fails.
#include <signal.h>
#include <unistd.h>
#include <catch2/catch.hpp>

#include <cstdlib>
#include <sstream>

#include "test_support.h"

using mtp::test::quoted;
using mtp::test::run_mtpsim;
namespace fs = std::filesystem;

namespace {

// Whether the test can run here; otherwise WARNs (or FAILs under $MTPSIM_REQUIRE_SLURM) and says why.
bool slurm_here() {
  std::string missing;
  for (const char* tool : {"slurmctld", "slurmd", "sbatch", "sinfo", "munged"})
    if (std::system(("command -v " + std::string(tool) + " > /dev/null 2>&1").c_str()) != 0)
      missing += std::string(missing.empty() ? "" : ", ") + tool;
  std::string why;
  if (!missing.empty())
    why = "Slurm is not installed (" + missing + " missing; apt-get install slurm-wlm munge)";
  else if (::geteuid() != 0)
    why = "not root (the private Slurm runs with SlurmUser=root)";
  if (why.empty()) return true;
  const char* require = std::getenv("MTPSIM_REQUIRE_SLURM");
  if (require && *require && std::string(require) != "0") FAIL("MTPSIM_REQUIRE_SLURM is set but " << why);
  WARN("skipped: " << why);
  return false;
}

}  // namespace

TEST_CASE("A sweep run as a Slurm job array and merged equals the sweep run locally", "[cli]") {
  if (!slurm_here()) return;
  mtp::test::ScratchDir dir("sweep_slurm");
  const auto cfg = mtp::test::write_text(
      dir.path() / "sl.toml",
      "[experiment]\nduration_s = 0.5\nwarmup_s = 0.1\n[motion]\nkind = \"constant_turn\"\nspeed_deg_s = "
      "100.0\n"
      "[display]\nscanout = \"rolling\"\n[app]\nrender_time_ms = 10.0\n[render_cost]\nkind = "
      "\"normal\"\nsd_ms = 3.0\n"
      "[sweep]\nseeds = [1, 2]\n[sweep.axes]\n\"display.refresh_hz\" = [60.0, 72.0, 90.0, 120.0]\n"
      "\"app.render_time_ms\" = [6.0, 10.0]\n");
  REQUIRE(run_mtpsim("sweep " + quoted(cfg) + " -q -o " + quoted(dir.path() / "local")).exit_code == 0);
  const fs::path exe = fs::path(MTPSIM_BINARY_DIR) / "sim" / "mtpsim";
  const fs::path scripts = mtp::test::source_dir() / "scripts";
  const fs::path out = dir.path() / "cluster";
  const std::string cmd = quoted(scripts / "slurm-local.sh") + " " + quoted(dir.path() / "slurm") +
                          " sbatch --wait --array=0-2 --output=" + quoted(dir.path() / "task-%a.log") + " " +
                          quoted(scripts / "slurm-sweep.sbatch") + " " + quoted(exe) + " " + quoted(cfg) +
                          " 3 " + quoted(out) + " > " + quoted(dir.path() / "slurm.log") + " 2>&1";
  const int rc = std::system(cmd.c_str());
  INFO(mtp::test::read_text(dir.path() / "slurm.log"));
  REQUIRE(rc == 0);
  const auto merged =
      run_mtpsim("merge " + quoted(out / "sweep.sqlite") + " " + quoted(out / "shard0" / "sweep.sqlite") +
                 " " + quoted(out / "shard1" / "sweep.sqlite") + " " +
                 quoted(out / "shard2" / "sweep.sqlite") + " --csv " + quoted(out / "sweep.csv"));
  INFO(merged.output);
  REQUIRE(merged.exit_code == 0);
  CHECK(mtp::test::read_text(out / "sweep.csv") == mtp::test::read_text(dir.path() / "local" / "sweep.csv"));
  // The daemons the script started (munged, slurmctld, slurmd, by the PIDs it noted) are gone.
  std::istringstream pids(mtp::test::read_text(dir.path() / "slurm" / "daemons.pid"));
  int n = 0;
  for (long pid; pids >> pid; ++n) CHECK_FALSE(::kill(static_cast<pid_t>(pid), 0) == 0);
  CHECK(n == 3);
}
