// sweep_bench: a sweep's throughput on 1 and 2 workers (mtpsim sweep -j 1, -j 2), with points of at
// least a second of wall time each, and the machine's load average at the start and the end (the runs
// share the cores with whatever else runs: a loaded machine scales less).
//   sweep_bench [points] [duration_s] [mtpsim]   (default 4 points of 600 s simulated, every line measured;
//                                                  mtpsim beside this bench: ../sim/mtpsim)
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>

namespace fs = std::filesystem;

namespace {

std::string loadavg() {
  std::ifstream in("/proc/loadavg");
  std::string one, five, fifteen;
  in >> one >> five >> fifteen;
  return one + " " + five + " " + fifteen + " (1, 5, 15 min)";
}

std::string quoted(const fs::path& p) {
  return "'" + p.string() + "'";
}

// Wall seconds of a shell command; exits when it fails.
double timed(const std::string& cmd) {
  const auto t0 = std::chrono::steady_clock::now();
  if (std::system(cmd.c_str()) != 0) {
    std::cerr << "sweep_bench: failed: " << cmd << "\n";
    std::exit(1);
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string read_text(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

int main(int argc, char** argv) {
  const int points = argc > 1 ? std::atoi(argv[1]) : 4;
  const double duration_s = argc > 2 ? std::atof(argv[2]) : 600.0;
  const fs::path mtpsim =
      argc > 3 ? fs::path(argv[3])
               : fs::canonical("/proc/self/exe").parent_path().parent_path() / "sim" / "mtpsim";
  if (points < 2 || duration_s <= 0 || !fs::exists(mtpsim)) {
    std::cerr << "usage: sweep_bench [points >= 2] [duration_s > 0] [mtpsim]\n";
    return 2;
  }
  char tmpl[] = "/tmp/mtpsim-sweep-bench-XXXXXX";
  if (!::mkdtemp(tmpl)) return 1;
  const fs::path dir(tmpl);
  std::string speeds;
  for (int i = 0; i < points; ++i) speeds += (i ? ", " : "") + std::to_string(50 + 25 * i) + ".0";
  const fs::path cfg = dir / "bench.toml";
  std::ofstream(cfg)
      << "[experiment]\nname = \"sweep_bench\"\nduration_s = " << duration_s
      << "\n[motion]\nkind = \"constant_turn\"\nspeed_deg_s = 100.0\n[display]\nscanout = \"rolling\"\n"
         "[metrics]\nlines = 0\nframes_csv = false\nbands_csv = false\nrows_csv = false\n"
         "[sweep.axes]\n\"motion.speed_deg_s\" = ["
      << speeds << "]\n";
  std::cout << "sweep_bench: " << points << " points of " << duration_s
            << " s simulated each (every line measured), on " << std::thread::hardware_concurrency()
            << " cores\n";
  std::cout << "load at start: " << loadavg() << "\n";
  const std::string base = quoted(mtpsim) + " ";
  const double one = timed(base + "run " + quoted(cfg) + " --sweep-point 0 -q -o " + quoted(dir / "single"));
  std::printf("one point alone:  %.2f s wall%s\n", one, one < 1.0 ? "  (under 1 s: raise duration_s)" : "");
  double rate[3] = {0, 0, 0};
  for (int jobs = 1; jobs <= 2; ++jobs) {
    const fs::path out = dir / ("j" + std::to_string(jobs));
    const double wall =
        timed(base + "sweep " + quoted(cfg) + " -q -j " + std::to_string(jobs) + " -o " + quoted(out));
    rate[jobs] = points / wall;
    std::printf("-j %d: %d points in %.2f s wall: %.3f points/s\n", jobs, points, wall, rate[jobs]);
  }
  std::printf("speedup on 2 workers: %.2fx (target 1.8x on 2 idle cores)\n", rate[2] / rate[1]);
  std::cout << "load at end:   " << loadavg() << "\n";
  const bool same = read_text(dir / "j1" / "sweep.csv") == read_text(dir / "j2" / "sweep.csv");
  std::cout << "sweep.csv of -j 1 and -j 2: " << (same ? "identical" : "DIFFERENT") << "\n";
  std::error_code ec;
  fs::remove_all(dir, ec);  // the bench's own temporary folder
  return same ? 0 : 1;
}
