// frame_timing.h: how the render benches time a frame (scene-spec.md §6), shared by render_bench,
// render_cost_bench and simplify_bench.
//
// Models: warm-up frames, then at least a number of frames and at least a wall-clock span; the median
// and the min-max of wall time per frame, and the median CPU time of the whole process per frame (the
// work, whatever the machine's load). Ignores: outlier rejection beyond taking the median.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace mtp::bench {

inline constexpr int kWarmupFrames = 3;
inline constexpr std::size_t kMinFrames = 7;

struct Timing {
  double median_ms = 0, min_ms = 0, max_ms = 0;
  std::size_t frames = 0;
  double cpu_median_ms = 0;  // CPU time of all the process's threads per frame: the work, whatever the load
};

// CPU time of the whole process (every thread), ms.
inline double process_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

inline Timing time_frames(const std::function<void()>& frame, double min_seconds,
                          std::size_t min_frames = kMinFrames) {
  using Clock = std::chrono::steady_clock;
  for (int i = 0; i < kWarmupFrames; ++i) frame();
  std::vector<double> ms, cpu;
  const auto start = Clock::now();
  while (ms.size() < min_frames ||
         std::chrono::duration<double>(Clock::now() - start).count() < min_seconds) {
    const auto t0 = Clock::now();
    const double c0 = process_cpu_ms();
    frame();
    cpu.push_back(process_cpu_ms() - c0);
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  std::sort(cpu.begin(), cpu.end());
  return {ms[ms.size() / 2], ms.front(), ms.back(), ms.size(), cpu[cpu.size() / 2]};
}

inline void print_load(const char* when) {
  double load[3] = {};
  if (getloadavg(load, 3) == 3)
    std::printf("load average %s: %.2f %.2f %.2f (1, 5, 15 min)\n", when, load[0], load[1], load[2]);
}

// The arguments of the benches that sweep frames into an output file: [--force] [--with-1m]
// [--min-seconds S] [out]. nullopt (after a message on stderr) for a usage error or an existing output
// without --force: a bench never overwrites a file it did not write.
struct SweepArgs {
  bool with_1m = false;
  double min_seconds = 0;
  std::filesystem::path out;
};
inline std::optional<SweepArgs> parse_sweep_args(int argc, char** argv, const char* bench,
                                                 const char* default_out, double default_min_seconds,
                                                 int& exit_code) {
  SweepArgs a{false, default_min_seconds, default_out};
  bool force = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--force") == 0) {
      force = true;
    } else if (std::strcmp(argv[i], "--with-1m") == 0) {
      a.with_1m = true;
    } else if (std::strcmp(argv[i], "--min-seconds") == 0 && i + 1 < argc) {
      a.min_seconds = std::atof(argv[++i]);
    } else if (argv[i][0] == '-') {
      std::fprintf(stderr, "usage: %s [--force] [--with-1m] [--min-seconds S] [%s]\n", bench, default_out);
      exit_code = 2;
      return std::nullopt;
    } else {
      a.out = argv[i];
    }
  }
  if (std::filesystem::exists(a.out) && !force) {
    std::fprintf(stderr, "%s: %s exists; refusing to overwrite it (--force to replace it)\n", bench,
                 a.out.string().c_str());
    exit_code = 1;
    return std::nullopt;
  }
  return a;
}

}  // namespace mtp::bench
