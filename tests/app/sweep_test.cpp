// mtpsim sweep end to end: each point byte-identical to a single run of its config, the tidy CSV and the
// database against the points' own summaries, located errors, the folder rules, and resuming after
// SIGKILL.
#include <sqlite3.h>
#include <sys/stat.h>
#include <catch2/catch.hpp>

#include <cmath>
#include <csignal>
#include <map>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "test_support.h"

using Catch::Matchers::Contains;
using Catch::Matchers::WithinRel;
using mtp::test::quoted;
using mtp::test::run_mtpsim;
namespace fs = std::filesystem;

namespace {

// The quickstart's turn, with a drawn render time so that seeds differ, and `sweep` appended.
fs::path write_sweep(const fs::path& dir, const std::string& sweep, double duration_s = 0.5) {
  return mtp::test::write_text(dir / "sw.toml",
                               "[experiment]\nname = \"sw\"\nduration_s = " + std::to_string(duration_s) +
                                   "\nwarmup_s = 0.1\n[motion]\nkind = \"constant_turn\"\n"
                                   "speed_deg_s = 100.0\n[display]\nrefresh_hz = 90.0\n"
                                   "scanout = \"rolling\"\n[app]\nrender_time_ms = 10.0\n"
                                   "[render_cost]\nkind = \"normal\"\nsd_ms = 3.0\n" +
                                   sweep);
}

const std::string kAxes =
    "[sweep]\nseeds = [1, 2, 3]\n[sweep.axes]\n\"display.refresh_hz\" = [60.0, 90.0]\n"
    "\"app.render_time_ms\" = [6.0, 10.0]\n";

std::vector<std::map<std::string, std::string>> read_csv(const fs::path& f) {
  std::istringstream in(mtp::test::read_text(f));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::stringstream h(line); std::getline(h, line, ',');) header.push_back(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::map<std::string, std::string> row;
    std::stringstream ls(line);
    std::string c;
    for (std::size_t i = 0; i < header.size(); ++i) {
      std::getline(ls, c, ',');
      row[header[i]] = c;
    }
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json summary(const fs::path& dir) {
  return nlohmann::json::parse(mtp::test::read_text(dir / "summary.json"));
}

// The rows of a query, each column as text.
std::vector<std::vector<std::string>> query(const fs::path& db, const std::string& sql) {
  sqlite3* h = nullptr;
  REQUIRE(sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  REQUIRE(sqlite3_prepare_v2(h, sql.c_str(), -1, &s, nullptr) == SQLITE_OK);
  std::vector<std::vector<std::string>> out;
  while (sqlite3_step(s) == SQLITE_ROW) {
    std::vector<std::string> row;
    for (int c = 0; c < sqlite3_column_count(s); ++c) {
      const auto* t = sqlite3_column_text(s, c);
      row.push_back(t ? reinterpret_cast<const char*>(t) : "NULL");
    }
    out.push_back(row);
  }
  sqlite3_finalize(s);
  sqlite3_close(h);
  return out;
}

}  // namespace

TEST_CASE("Each point of a sweep writes byte for byte what a single run of that point's config writes",
          "[cli]") {
  mtp::test::ScratchDir dir("sweep_identical");
  const auto cfg = write_sweep(dir.path(), kAxes);
  const auto r = run_mtpsim("sweep " + quoted(cfg) + " -j 2 -o " + quoted(dir.path() / "out"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  // Point 3 is the last of the product (90 Hz, 10 ms); with seed 2.
  const auto single =
      run_mtpsim("run " + quoted(cfg) + " --set display.refresh_hz=90.0 --set app.render_time_ms=10.0" +
                 " --seed 2 -q -o " + quoted(dir.path() / "single"));
  REQUIRE(single.exit_code == 0);
  const fs::path point = dir.path() / "out" / "points" / "0003-seed2";
  CHECK(mtp::test::snapshot(point) == mtp::test::snapshot(dir.path() / "single"));
  CHECK(summary(point)["config"]["display"]["refresh_hz"] == 90.0);
  CHECK_FALSE(summary(point)["config"].contains("sweep"));
  // Every run is there, and the seeds differ.
  for (int p = 0; p < 4; ++p)
    for (int s = 1; s <= 3; ++s)
      CHECK(fs::exists(dir.path() / "out" / "points" /
                       ("000" + std::to_string(p) + "-seed" + std::to_string(s)) / "summary.json"));
  CHECK(summary(dir.path() / "out" / "points" / "0003-seed1")["error_px"]["mean"] !=
        summary(point)["error_px"]["mean"]);
}

TEST_CASE("The sweep's CSV gives each statistic's mean and t interval across seeds, its database every run",
          "[cli]") {
  mtp::test::ScratchDir dir("sweep_csv");
  const auto cfg = write_sweep(dir.path(), kAxes);
  const auto r = run_mtpsim("sweep " + quoted(cfg) + " -q -o " + quoted(dir.path() / "out"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto rows = read_csv(dir.path() / "out" / "sweep.csv");
  REQUIRE(rows.size() == 4);
  const double t2 = 0.95 * std::sqrt(2 / (1 - 0.95 * 0.95));  // t(0.975, 2), closed form
  for (int p = 0; p < 4; ++p) {
    const auto& row = rows[static_cast<std::size_t>(p)];
    CHECK(row.at("point") == std::to_string(p));
    CHECK(row.at("display.refresh_hz") == (p < 2 ? "60" : "90"));
    CHECK(row.at("app.render_time_ms") == (p % 2 ? "10" : "6"));
    CHECK(row.at("seeds") == "3");
    for (const char* stat : {"error_px.mean", "latency_ms.p95", "presentation.frames_dropped"}) {
      std::vector<double> v;
      for (int s = 1; s <= 3; ++s) {
        const auto j = summary(dir.path() / "out" / "points" /
                               ("000" + std::to_string(p) + "-seed" + std::to_string(s)));
        const std::string name = stat;
        v.push_back(j[name.substr(0, name.find('.'))][name.substr(name.find('.') + 1)].get<double>());
      }
      const double mean = (v[0] + v[1] + v[2]) / 3;
      double ss = 0;
      for (double x : v) ss += (x - mean) * (x - mean);
      const double half = t2 * std::sqrt(ss / 2) / std::sqrt(3.0);
      INFO("point " << p << " " << stat);
      CHECK_THAT(std::stod(row.at(stat)), WithinRel(mean, 1e-12));
      CHECK_THAT(std::stod(row.at(std::string(stat) + ".ci95_low")),
                 WithinRel(mean - half, 1e-9) || Catch::Matchers::WithinAbs(mean - half, 1e-9));
      CHECK_THAT(std::stod(row.at(std::string(stat) + ".ci95_high")),
                 WithinRel(mean + half, 1e-9) || Catch::Matchers::WithinAbs(mean + half, 1e-9));
    }
  }
  const fs::path db = dir.path() / "out" / "sweep.sqlite";
  CHECK(query(db, "SELECT value FROM sweep WHERE key = 'program'")[0][0] == "mtpsim sweep database");
  CHECK(query(db, "SELECT count(*) FROM points")[0][0] == "12");
  const auto p3 = query(db,
                        "SELECT point, seed, \"display.refresh_hz\", \"app.render_time_ms\" FROM points "
                        "WHERE run = '0003-seed2'");
  REQUIRE(p3.size() == 1);
  CHECK(p3[0] == std::vector<std::string>{"3", "2", "90.0", "10.0"});
  const auto run = summary(dir.path() / "out" / "points" / "0003-seed2");
  CHECK(std::stod(query(
            db,
            "SELECT value FROM statistics WHERE run = '0003-seed2' AND statistic = 'error_px.p95'")[0][0]) ==
        Approx(run["error_px"]["p95"].get<double>()).epsilon(1e-14));
  // lines: rows.csv in long form, one row per line and column after line, physical and eye.
  std::istringstream rows_csv(
      mtp::test::read_text(dir.path() / "out" / "points" / "0003-seed2" / "rows.csv"));
  std::string header, line;
  std::getline(rows_csv, header);
  std::size_t n = 0;
  while (std::getline(rows_csv, line)) ++n;
  const auto columns = static_cast<std::size_t>(std::count(header.begin(), header.end(), ',')) + 1;
  CHECK(query(db, "SELECT count(*) FROM lines WHERE run = '0003-seed2'")[0][0] ==
        std::to_string(n * (columns - 3)));
  CHECK(query(db,
              "SELECT count(*) FROM point_statistics WHERE point = 3 AND statistic = 'error_px.mean' AND "
              "seeds = 3")[0][0] == "1");
}

TEST_CASE("A bad sweep is refused before any run, naming the point, the key and its line", "[cli]") {
  mtp::test::ScratchDir dir("sweep_bad");
  auto refused = [&](const std::string& sweep) {
    const auto cfg = write_sweep(dir.path(), sweep);
    const auto r = run_mtpsim("sweep " + quoted(cfg) + " -o " + quoted(dir.path() / "out"));
    CHECK(r.exit_code == 1);
    CHECK_FALSE(fs::exists(dir.path() / "out"));
    return r.output;
  };
  CHECK_THAT(refused("[sweep.axes]\n\"display.refrsh_hz\" = [60.0]\n"),
             Contains("sweep point 0 (display.refrsh_hz = 60.0): ") &&
                 Contains("sw.toml:17:1: key 'display.refrsh_hz': unknown key"));
  CHECK_THAT(refused("[sweep.axes]\n\"display.refresh_hz\" = []\n"),
             Contains("sw.toml:17:1: key 'sweep.axes.display.refresh_hz': empty axis"));
  CHECK_THAT(refused("[sweep.axes]\n\"display.refresh_hz\" = [60.0, 0.5]\n"),
             Contains("sweep point 1 (display.refresh_hz = 0.5): ") &&
                 Contains("sw.toml:17:31: key 'display.refresh_hz': value 0.5 is out of range"));
  CHECK_THAT(refused("[[sweep.points]]\n\"app.render_time_ms\" = "
                     "6.0\n[[sweep.points]]\n\"render_cost.sd_ms\" = \"big\"\n"),
             Contains("sweep point 1 (render_cost.sd_ms = 'big'): ") &&
                 Contains("sw.toml:19:23: key 'render_cost.sd_ms': expected a number"));
  CHECK_THAT(refused(""), Contains("no [sweep] table"));
  const auto cfg = write_sweep(dir.path(), kAxes);
  const auto axis =
      run_mtpsim("sweep " + quoted(cfg) + " --set display.refresh_hz=120 -o " + quoted(dir.path() / "out"));
  CHECK(axis.exit_code == 1);
  CHECK_THAT(axis.output, Contains("--set display.refresh_hz: the key is an axis of the file's [sweep]"));
  const auto shard = run_mtpsim("sweep " + quoted(cfg) + " --shard 3/3 -o " + quoted(dir.path() / "out"));
  CHECK(shard.exit_code == 2);
  CHECK_THAT(shard.output, Contains("--shard '3/3': expected K/N with 0 <= K < N"));
}

TEST_CASE("A sweep writes only into its own folder: a user's folder or another sweep's is refused", "[cli]") {
  mtp::test::ScratchDir dir("sweep_folder");
  const auto cfg = write_sweep(dir.path(), "[sweep.axes]\n\"display.refresh_hz\" = [60.0, 90.0]\n");
  fs::create_directories(dir.path() / "mine");
  mtp::test::write_text(dir.path() / "mine" / "notes.txt", "keep");
  const std::string before = mtp::test::snapshot(dir.path() / "mine");
  const auto user = run_mtpsim("sweep " + quoted(cfg) + " -o " + quoted(dir.path() / "mine"));
  CHECK(user.exit_code == 1);
  CHECK_THAT(user.output, Contains("a folder mtpsim's sweep did not write"));
  CHECK(mtp::test::snapshot(dir.path() / "mine") == before);
  REQUIRE(run_mtpsim("sweep " + quoted(cfg) + " -q -o " + quoted(dir.path() / "out")).exit_code == 0);
  // The same sweep again: every point is finished, none runs.
  const auto again = run_mtpsim("sweep " + quoted(cfg) + " -o " + quoted(dir.path() / "out"));
  CHECK(again.exit_code == 0);
  CHECK_THAT(again.output, Contains("2 runs in shard 0/1, 2 finished before"));
  const auto other =
      run_mtpsim("sweep " + quoted(cfg) + " --set app.render_time_ms=4 -o " + quoted(dir.path() / "out"));
  CHECK(other.exit_code == 1);
  CHECK_THAT(other.output, Contains("holds another sweep (") && Contains("not this one ("));
  mtp::test::write_text(dir.path() / "out" / "points" / "extra.txt", "mine");
  const auto extra = run_mtpsim("sweep " + quoted(cfg) + " -o " + quoted(dir.path() / "out"));
  CHECK(extra.exit_code == 1);
  CHECK_THAT(extra.output, Contains("holds 'extra.txt', which is no run of this sweep"));
}

TEST_CASE("A sweep killed with SIGKILL and rerun redoes no finished point and loses none", "[cli]") {
  mtp::test::ScratchDir dir("sweep_resume");
  // Eight points of about a tenth of a second each, one at a time.
  const auto cfg = write_sweep(
      dir.path(), "[sweep.axes]\n\"app.render_time_ms\" = [3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0]\n", 60.0);
  const fs::path out = dir.path() / "out";
  auto finished = [&] {
    std::vector<fs::path> done;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(out / "points", ec))
      if (e.path().filename().string()[0] != '.' && fs::exists(e.path() / "summary.json"))
        done.push_back(e.path());
    return done;
  };
  {
    mtp::test::SpawnedMtpsim sweep({"sweep", cfg.string(), "-j", "1", "-o", out.string()},
                                   dir.path() / "first.log");
    REQUIRE(mtp::test::wait_until([&] { return finished().size() >= 3; }, 60));
    sweep.signal(SIGKILL);
    const auto ended = sweep.wait(10);
    CHECK(ended.signal == SIGKILL);
  }
  const auto done = finished();
  INFO(done.size() << " finished when killed");
  REQUIRE(done.size() >= 3);
  REQUIRE(done.size() < 8);
  std::map<fs::path, std::pair<ino_t, long>> stamp;
  for (const auto& d : done) {
    struct stat st {};
    REQUIRE(::stat((d / "summary.json").c_str(), &st) == 0);
    stamp[d] = {st.st_ino, st.st_mtim.tv_nsec + 1000000000L * (st.st_mtim.tv_sec % 1000)};
  }
  const auto rerun = run_mtpsim("sweep " + quoted(cfg) + " -j 1 -o " + quoted(out));
  INFO(rerun.output);
  REQUIRE(rerun.exit_code == 0);
  CHECK_THAT(rerun.output, Contains(std::to_string(done.size()) + " finished before"));
  CHECK(finished().size() == 8);
  for (const auto& [d, s] : stamp) {
    struct stat st {};
    REQUIRE(::stat((d / "summary.json").c_str(), &st) == 0);
    CHECK(st.st_ino == s.first);
    CHECK(st.st_mtim.tv_nsec + 1000000000L * (st.st_mtim.tv_sec % 1000) == s.second);
  }
  // The resumed sweep's table is the uninterrupted one's.
  REQUIRE(run_mtpsim("sweep " + quoted(cfg) + " -q -o " + quoted(dir.path() / "clean")).exit_code == 0);
  CHECK(mtp::test::read_text(out / "sweep.csv") == mtp::test::read_text(dir.path() / "clean" / "sweep.csv"));
  // Nothing of the killed run is left: no staging folder or lock in points/.
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out / "points", ec))
    CHECK(e.path().filename().string()[0] != '.');
}

TEST_CASE("A sweep whose run fails exits 1 naming the run, writes no table and keeps the finished points",
          "[cli]") {
  mtp::test::ScratchDir dir("sweep_fail");
  // The second point passes every check but measures nothing (its warm-up is the whole run).
  const auto cfg = write_sweep(dir.path(),
                               "[[sweep.points]]\n\"app.render_time_ms\" = 6.0\n[[sweep.points]]\n"
                               "\"experiment.warmup_s\" = 0.4999\n");
  const auto r = run_mtpsim("sweep " + quoted(cfg) + " -j 1 -o " + quoted(dir.path() / "out"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("nothing was measured") && Contains("1 of 2 runs failed (0001)") &&
                           Contains("rerun the same command to run only the rest"));
  CHECK(fs::exists(dir.path() / "out" / "points" / "0000" / "summary.json"));
  CHECK_FALSE(fs::exists(dir.path() / "out" / "points" / "0001"));
  CHECK_FALSE(fs::exists(dir.path() / "out" / "sweep.csv"));
  CHECK_FALSE(fs::exists(dir.path() / "out" / "sweep.sqlite"));
}

TEST_CASE("SIGTERM stops a sweep and its runs: exit 143, the finished points kept, no partial table",
          "[cli]") {
  mtp::test::ScratchDir dir("sweep_term");
  // Points of about a second each: the second is under way when the signal comes.
  const auto cfg = write_sweep(dir.path(), "[sweep.axes]\n\"app.render_time_ms\" = [3.0, 4.0]\n", 1200.0);
  const fs::path out = dir.path() / "out";
  mtp::test::SpawnedMtpsim sweep({"sweep", cfg.string(), "-j", "1", "-o", out.string()}, dir.path() / "log");
  auto second_under_way = [&] {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(out / "points", ec))
      if (e.path().filename().string().rfind(".0001.partial-", 0) == 0) return true;
    return false;
  };
  REQUIRE(mtp::test::wait_until(second_under_way, 60));
  sweep.signal(SIGTERM);
  const auto ended = sweep.wait(30);
  CHECK(ended.exit_code == 143);
  CHECK_THAT(mtp::test::read_text(dir.path() / "log"),
             Contains("interrupted (SIGTERM); finished points are kept"));
  CHECK(fs::exists(out / "points" / "0000" / "summary.json"));
  CHECK_FALSE(fs::exists(out / "points" / "0001"));  // the run under way stopped too, writing nothing
  CHECK_FALSE(fs::exists(out / "sweep.csv"));
  // The stopped run removed its staging folder and lock: nothing hidden is left in points/.
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out / "points", ec))
    CHECK(e.path().filename().string()[0] != '.');
}
