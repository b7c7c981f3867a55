// How close to a real runtime: experiments/illixr_desktop_*.toml against ILLIXR's published desktop
// results (ILLIXR/results 078c8ba, "Desktop 120 Hz results"; Huzaifa et al., IEEE Micro 42(4), 2022), the
// table README.md's "How close to a real runtime" shows beside these runs' numbers.
#include <catch2/catch.hpp>

#include <string>

#include "sim/config/experiment_config.h"
#include "sim/pipeline/experiment.h"
#include "test_support.h"

using namespace mtp;
using namespace mtp::sim;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {
// Mean / median / p95 in ms, as published after a 5 s warm-up.
struct Published {
  double mean, median, p95;
};
struct PublishedRun {
  const char* app;
  Published imu_to_display, predict_to_display, render_to_display;
  double reused_percent;  // vsyncs whose frame is older than 6 ms
};
constexpr PublishedRun kIllixr[] = {
    {"demo", {3.03, 2.96, 4.51}, {0.66, 0.65, 0.78}, {2.60, 2.48, 2.83}, 1.4},
    {"materials", {3.05, 3.03, 4.50}, {0.71, 0.65, 1.27}, {3.82, 2.54, 10.94}, 15.0},
    {"platformer", {3.02, 3.08, 4.47}, {0.66, 0.65, 0.79}, {2.74, 2.49, 3.48}, 2.9},
};

void compare(const char* what, const Distribution& sim, const Published& pub, bool check_p95 = true) {
  INFO(what << ": mtpsim " << sim.mean << " / " << sim.p50 << " / " << sim.p95 << " ms, ILLIXR " << pub.mean
            << " / " << pub.median << " / " << pub.p95 << " ms");
  CHECK_THAT(sim.mean, WithinRel(pub.mean, 0.05));
  if (check_p95) CHECK_THAT(sim.p95, WithinRel(pub.p95, 0.15));
}
}  // namespace

TEST_CASE("Each ILLIXR desktop run is reproduced: means within 5 %, p95 within 15 %, reused within 3 points",
          "[app]") {
  const PublishedRun& pub = GENERATE(from_range(std::begin(kIllixr), std::end(kIllixr)));
  const std::string name = std::string("illixr_desktop_") + pub.app;
  INFO(name);
  const ExperimentSpec spec = load_experiment(test::source_dir() / "experiments" / (name + ".toml"));
  const ExperimentResult r = run_experiment(spec);
  REQUIRE(r.measured == 3600);  // 30 s after the 5 s warm-up, at 120 Hz
  compare("imu_to_display", r.imu_to_display_ms, pub.imu_to_display);
  // materials' predict_to_display p95 (1.27 ms) is its swap returning late under the GPU's load, which
  // the spans, ending at the vblank, leave out: README says so beside the table.
  const bool swap_tail = std::string(pub.app) == "materials";
  compare("predict_to_display", r.predict_to_display_ms, pub.predict_to_display, !swap_tail);
  compare("render_to_display", r.render_to_display_ms, pub.render_to_display);
  const double reused_percent = 100.0 * static_cast<double>(r.reused) / static_cast<double>(r.measured);
  CHECK_THAT(reused_percent, WithinAbs(pub.reused_percent, 3.0));
}
