// sweep_command.cpp: `mtpsim sweep CONFIG [-o DIR] [-j N] [--shard K/N] [--set ...]` and
// `mtpsim merge OUT IN...`.
//
// A sweep checks every point first (each the file with its point's keys and the --set arguments, read as
// `mtpsim run` reads it), then runs each point and seed not finished yet as its own process,
// `mtpsim run CONFIG --sweep-point I [--seed S] [--set ...] -o DIR/points/<run> -q`, up to N at once, so
// that every point's results are byte for byte those of a single run of that point's config. It then
// gathers this shard's points into DIR/sweep.sqlite and DIR/sweep.csv (sweep_db.h).
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include "sim/app/commands.h"
#include "sim/app/interrupt.h"
#include "sim/app/output_paths.h"
#include "sim/app/sweep_db.h"
#include "sim/app/sweep_folder.h"
#include "sim/config/experiment_config.h"
#include "sim/core/random.h"

namespace mtp::app {

namespace fs = std::filesystem;

namespace {

struct SweepOptions {
  std::string config, out_dir, shard;
  int jobs = 0;
  bool quiet = false;
  sim::Overrides overrides;
};

struct Shard {
  std::size_t index = 0, count = 1;
};

// "K/N" with 0 <= K < N, decimal; nullopt otherwise.
std::optional<Shard> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) return std::nullopt;
  const auto k = sim::parse_seed(text.substr(0, slash)), n = sim::parse_seed(text.substr(slash + 1));
  if (!k || !n || *n == 0 || *k >= *n || *n > 1000000) return std::nullopt;
  return Shard{static_cast<std::size_t>(*k), static_cast<std::size_t>(*n)};
}

std::string read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// FNV-1a of the config file's bytes and each --set argument: two runs are one sweep when it agrees.
std::string config_hash(const fs::path& file, const std::vector<std::string>& sets) {
  std::string all = read_bytes(file);
  for (const auto& s : sets) all += std::string(1, '\0') + s;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(stable_hash(all)));
  return hex;
}

struct PlannedRun {
  sim::SweepRun run;
  std::optional<std::uint64_t> seed;
};

// Every run of the sweep (all shards), in order: point by point, each point's seeds in the listed order.
std::vector<PlannedRun> plan_runs(const config::SweepPlan& plan) {
  std::vector<PlannedRun> runs;
  const int width = plan.points.size() > 10000 ? 6 : 4;
  for (std::size_t i = 0; i < plan.points.size(); ++i) {
    char id[32];
    std::snprintf(id, sizeof id, "%0*zu", width, i);
    if (plan.seeds.empty()) {
      runs.push_back({{id, i, plan.points[i].values}, std::nullopt});
      continue;
    }
    for (const std::uint64_t s : plan.seeds)
      runs.push_back({{std::string(id) + "-seed" + std::to_string(s), i, plan.points[i].values}, s});
  }
  return runs;
}

// Reads every point as `mtpsim run` will (files included); throws naming the point that fails. Returns
// the experiment's name (point 0's) and every input file of every point.
std::pair<std::string, std::vector<fs::path>> check_points(const SweepOptions& o,
                                                           const config::SweepPlan& plan) {
  std::string name;
  std::vector<fs::path> inputs;
  for (std::size_t i = 0; i < plan.points.size(); ++i) {
    sim::Overrides ov = o.overrides;
    ov.sweep_point = i;
    try {
      const sim::ExperimentSpec spec = sim::load_experiment(
          o.config, plan.seeds.empty() ? std::nullopt : std::optional(plan.seeds[0]), ov);
      if (i == 0) name = spec.name;
      for (const auto& p : spec.inputs)
        if (std::find(inputs.begin(), inputs.end(), p) == inputs.end()) inputs.push_back(p);
    } catch (const std::exception& e) {
      throw config::ConfigError("sweep point " + std::to_string(i) + " (" + config::describe(plan.points[i]) +
                                "): " + e.what());
    }
  }
  return {name, inputs};
}

// The command line of one run: mtpsim run CONFIG --sweep-point I [--seed S] [--set ...] -o DIR -q.
std::vector<std::string> run_args(const SweepOptions& o, const PlannedRun& r, const fs::path& out) {
  std::vector<std::string> a = {"mtpsim", "run", o.config, "--sweep-point", std::to_string(r.run.point)};
  if (r.seed) a.insert(a.end(), {"--seed", std::to_string(*r.seed)});
  for (const auto& s : o.overrides.sets) a.insert(a.end(), {"--set", s});
  a.insert(a.end(), {"-o", out.string(), "-q"});
  return a;
}

// Starts `args` as a child of this process (the executable itself), which dies with it (a sweep killed
// with SIGKILL leaves no run going on; the next one redoes only the unfinished).
pid_t spawn(const fs::path& exe, const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& s : args) argv.push_back(const_cast<char*>(s.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  if (pid < 0) throw std::runtime_error("cannot start a run: fork failed");
  return pid;
}

struct Outcome {
  std::vector<std::string> failed;
  int interrupted = 0;  // the signal that stopped the sweep
};

// Runs `todo` with at most `jobs` at once; a signal to the sweep reaches its runs, which stop and write
// nothing, and no further run starts.
Outcome run_all(const SweepOptions& o, const sim::SweepFolder& folder,
                const std::vector<const PlannedRun*>& todo, int jobs, std::size_t done_before,
                std::size_t total) {
  const fs::path exe = fs::read_symlink("/proc/self/exe");
  std::map<pid_t, std::pair<const PlannedRun*, std::chrono::steady_clock::time_point>> running;
  Outcome out;
  std::size_t next = 0, done = done_before;
  bool forwarded = false;
  while (next < todo.size() || !running.empty()) {
    if (const int sig = sim::interrupt_signal(); sig && !forwarded) {
      out.interrupted = sig;
      for (const auto& [pid, r] : running) ::kill(pid, sig);
      forwarded = true;
    }
    while (!out.interrupted && next < todo.size() && static_cast<int>(running.size()) < jobs) {
      const PlannedRun* r = todo[next++];
      running[spawn(exe, run_args(o, *r, folder.point_dir(r->run.id)))] = {r,
                                                                           std::chrono::steady_clock::now()};
    }
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid <= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      continue;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const PlannedRun* r = it->second.first;
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.second).count();
    running.erase(it);
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (!ok && !out.interrupted) out.failed.push_back(r->run.id);
    if (ok) ++done;
    if (!o.quiet && !out.interrupted)
      std::fprintf(stderr, "mtpsim: sweep: %zu/%zu %s %s (%.1f s)\n", done, total, r->run.id.c_str(),
                   ok ? "done" : "FAILED", wall);
  }
  return out;
}

// Builds DIR/sweep.sqlite and DIR/sweep.csv from the shard's finished points.
void gather(const sim::SweepFolder& folder, const sim::SweepIdentity& id,
            const std::vector<const PlannedRun*>& runs) {
  const fs::path staged = folder.staged("sweep.sqlite");
  std::string csv;
  {
    sim::SweepDb db = sim::SweepDb::create(staged, id);
    for (const PlannedRun* r : runs) {
      const fs::path dir = folder.point_dir(r->run.id);
      const auto summary = nlohmann::json::parse(read_bytes(dir / "summary.json"));
      const std::string rows = fs::exists(dir / "rows.csv") ? read_bytes(dir / "rows.csv") : std::string();
      db.add_run(r->run, summary, rows);
    }
    db.update_point_statistics();
    csv = db.tidy_csv();
  }
  folder.commit_file("sweep.sqlite");
  folder.write_file("sweep.csv", csv);
}

int run_sweep(const SweepOptions& o) {
  Shard shard;
  if (!o.shard.empty()) {
    const auto s = parse_shard(o.shard);
    if (!s) {
      std::cerr << "mtpsim: error: --shard '" << o.shard
                << "': expected K/N with 0 <= K < N (K as $SLURM_ARRAY_TASK_ID of sbatch --array=0-(N-1))\n";
      return 2;
    }
    shard = *s;
  }
  if (o.jobs < 0) {
    std::cerr << "mtpsim: error: -j " << o.jobs << ": the number of runs at once is at least 1\n";
    return 2;
  }
  const int jobs = o.jobs > 0 ? o.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const auto t0 = std::chrono::steady_clock::now();
  auto doc = config::Document::load(o.config);
  const config::SweepPlan plan = config::read_sweep(*doc);
  for (const auto& s : o.overrides.sets) {
    const std::string key = s.substr(0, s.find('='));
    if (std::find(plan.keys.begin(), plan.keys.end(), key) != plan.keys.end())
      throw config::ConfigError("--set " + key +
                                ": the key is an axis of the file's [sweep]; a sweep sets it per point");
  }
  const auto [name, inputs] = check_points(o, plan);
  const std::vector<PlannedRun> runs = plan_runs(plan);
  const sim::SweepIdentity id{o.config, config_hash(o.config, o.overrides.sets), plan.keys};
  std::vector<std::string> ids;
  for (const auto& r : runs) ids.push_back(r.run.id);
  const fs::path dir = o.out_dir.empty() ? fs::path("results") / (name + "-sweep") : fs::path(o.out_dir);
  sim::throw_if_interrupted();
  const sim::SweepFolder folder(dir, id, ids, inputs);
  std::vector<const PlannedRun*> mine, todo;
  for (const auto& r : runs)
    if (r.run.point % shard.count == shard.index) mine.push_back(&r);
  for (const PlannedRun* r : mine)
    if (!folder.finished(r->run.id)) todo.push_back(r);
  if (!o.quiet)
    std::fprintf(stderr,
                 "mtpsim: sweep %s: %zu points x %zu seeds; %zu runs in shard %zu/%zu, %zu finished before, "
                 "%d at once\n",
                 name.c_str(), plan.points.size(), std::max<std::size_t>(1, plan.seeds.size()), mine.size(),
                 shard.index, shard.count, mine.size() - todo.size(), jobs);
  const Outcome out = run_all(o, folder, todo, jobs, mine.size() - todo.size(), mine.size());
  if (out.interrupted) throw sim::Interrupted(out.interrupted);
  if (!out.failed.empty()) {
    std::string list;
    for (const auto& f : out.failed) list += (list.empty() ? "" : ", ") + f;
    std::cerr << "mtpsim: error: sweep " << name << ": " << out.failed.size() << " of " << todo.size()
              << " runs failed (" << list << "); the finished ones are kept in " << (dir / "points").string()
              << ": rerun the same command to run only the rest\n";
    return 1;
  }
  gather(folder, id, mine);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!o.quiet) {
    std::cout << "  results: " << dir.string() << "/ (sweep.csv, sweep.sqlite, points/)\n" << std::flush;
    std::fprintf(stderr, "mtpsim: sweep %s: %zu runs (%zu run now) in %.3f s wall\n", name.c_str(),
                 mine.size(), todo.size(), wall);
  }
  return 0;
}

struct MergeOptions {
  std::string out, csv;
  std::vector<std::string> inputs;
};

int run_merge(const MergeOptions& o) {
  const fs::path out(o.out);
  std::error_code ec;
  std::vector<fs::path> inputs(o.inputs.begin(), o.inputs.end());
  if (!o.csv.empty()) sim::check_new_output_file(o.csv, inputs);
  const bool exists = fs::exists(fs::symlink_status(out, ec));
  const fs::path staged =
      out.parent_path() / ("." + out.filename().string() + ".partial-" + std::to_string(::getpid()));
  fs::remove(staged, ec);
  {
    // The first database (OUT itself when it exists) fixes the sweep; every other one must be of it.
    const sim::SweepDb first = sim::SweepDb::open(exists ? out : inputs.at(0));
    for (const auto& in : inputs)
      if (fs::exists(out) && fs::equivalent(in, out, ec))
        throw sim::OutputError("'" + in.string() + "' is OUT itself; merge writes OUT from the others");
    sim::SweepDb db = sim::SweepDb::create(staged, first.identity());
    if (exists) db.merge_from(out);
    for (const auto& in : inputs) db.merge_from(in);
    db.update_point_statistics();
    if (!o.csv.empty()) {
      std::ofstream f(o.csv, std::ios::binary);
      f << db.tidy_csv();
      if (!f.flush()) throw sim::OutputError("'" + o.csv + "': write failed");
    }
    std::cerr << "mtpsim: merge: " << db.run_count() << " runs in " << out.string() << "\n";
  }
  fs::rename(staged, out, ec);
  if (ec)
    throw sim::OutputError("'" + out.string() + "': cannot move the database into place: " + ec.message());
  return 0;
}

}  // namespace

void add_sweep_commands(CLI::App& app, int& exit_code) {
  auto so = std::make_shared<SweepOptions>();
  CLI::App* sweep =
      app.add_subcommand("sweep", "Run every point of an experiment file's [sweep] and gather their results");
  sweep->add_option("config", so->config, "Experiment file (TOML) with a [sweep] table")->required();
  sweep->add_option("-o,--output", so->out_dir, "Sweep folder (default: results/<experiment name>-sweep)");
  sweep->add_option("-j,--jobs", so->jobs, "Runs at once (default: the machine's cores)");
  sweep->add_option("--shard", so->shard,
                    "Run only shard K of N (points with index % N == K; K from 0, as $SLURM_ARRAY_TASK_ID)");
  sweep->add_flag("-q,--quiet", so->quiet, "Print nothing on success");
  add_set_option(*sweep, so->overrides.sets);
  sweep->callback([so, &exit_code] {
    const sim::InterruptGuard interrupts;
    try {
      exit_code = run_sweep(*so);
    } catch (const sim::Interrupted& e) {
      std::cerr << "mtpsim: " << e.what() << "; finished points are kept (rerun to resume)\n";
      exit_code = e.exit_code();
    } catch (const std::exception& e) {
      std::cerr << "mtpsim: error: " << e.what() << "\n";
      exit_code = 1;
    }
  });

  auto mo = std::make_shared<MergeOptions>();
  CLI::App* merge = app.add_subcommand("merge", "Merge sweep databases (shards of one sweep) into OUT");
  merge->add_option("out", mo->out, "The merged database (created, or an earlier merge's, merged into)")
      ->required();
  merge->add_option("inputs", mo->inputs, "Sweep databases (DIR/sweep.sqlite of each shard)")->required();
  merge->add_option("--csv", mo->csv, "Also write the merged tidy CSV to this new file");
  merge->callback([mo, &exit_code] {
    try {
      exit_code = run_merge(*mo);
    } catch (const std::exception& e) {
      std::cerr << "mtpsim: error: " << e.what() << "\n";
      exit_code = 1;
    }
  });
}

}  // namespace mtp::app
