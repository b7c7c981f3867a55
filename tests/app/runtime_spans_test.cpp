// A runtime's logged spans (imu_to_display, predict_to_display, render_to_display, the swap taken as the
// refresh's vblank) against closed forms, and [compositor] wake = "fraction" against its own timing.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "sim/config/experiment_config.h"
#include "sim/pipeline/experiment.h"
#include "test_support.h"

using namespace mtp;
using namespace mtp::sim;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;

namespace {
ExperimentResult run_text(const std::string& name, const std::string& text) {
  test::ScratchDir dir("runtime_spans");
  return run_experiment(load_experiment(test::write_text(dir.path() / (name + ".toml"), text)));
}

const std::string kHead =
    "[experiment]\nduration_s = 3\nwarmup_s = 0.5\n[motion]\nkind = \"constant_turn\"\n"
    "[display]\nrefresh_hz = 120\n";
}  // namespace

TEST_CASE("Direct double-buffered FIFO: each span is its closed form from the vblank the frame is latched at",
          "[sim]") {
  // An ideal tracker read at the frame's start (the vblank its image came free), a 3 ms render, shown at
  // the next vblank: predict_to_display is one period, render_to_display one period less 3 ms, and
  // imu_to_display adds the sample's age (the 1 kHz ideal tracker, no transport latency).
  const ExperimentResult r =
      run_text("direct", kHead + "[app]\nrender_time_ms = 3\n[tracker]\nkind = \"ideal\"\nrate_hz = 1000\n");
  REQUIRE(r.frames.size() > 200);
  for (const DisplayedFrame& f : r.frames) {
    const double period_ms = 1000.0 / 120.0;
    REQUIRE_THAT(f.predict_to_display_ms, WithinAbs(period_ms, 1e-6));
    REQUIRE_THAT(f.render_to_display_ms, WithinAbs(period_ms - 3.0, 1e-6));
    REQUIRE_THAT(f.imu_to_display_ms,
                 WithinAbs(f.predict_to_display_ms + (f.pose_time - f.sensor_time).millis(), 1e-9));
    REQUIRE(f.imu_to_display_ms - f.predict_to_display_ms < 1.0);
  }
  // Every frame is 5.3 ms old at its swap: none is "reused" (older than 6 ms) ...
  CHECK(r.reused == 0);
  CHECK_THAT(r.render_to_display_ms.mean, WithinAbs(1000.0 / 120.0 - 3.0, 1e-6));
  // ... and with a 2 ms render each is 6.3 ms old: every refresh counts as reused.
  const ExperimentResult r2 = run_text("direct2", kHead + "[app]\nrender_time_ms = 2\n");
  CHECK(r2.reused == r2.measured);
}

TEST_CASE("With a compositor the spans run from the warp's pose read and the frame's submission", "[sim]") {
  // margin mode: the warp reads the pose exactly margin_ms before the vblank it is latched at; a paced
  // 4 ms frame is submitted safety + 1 ns before the deadline (the margin): render_to_display is
  // margin + safety + 1 ns (a fixed render time, so the pacer's estimate is exact).
  const ExperimentResult r = run_text(
      "comp",
      kHead +
          "[app]\nrender_time_ms = 4\nimage_count = 3\n[compositor]\nenabled = true\nmargin_ms = 1.5\n"
          "warp_ms = 0.5\n[pacer]\nenabled = true\nsafety_ms = 0.7\n");
  REQUIRE(r.frames.size() > 200);
  for (const DisplayedFrame& f : r.frames) {
    REQUIRE(f.warped);
    REQUIRE_THAT(f.predict_to_display_ms, WithinAbs(1.5, 1e-9));
    REQUIRE_THAT(f.render_to_display_ms, WithinAbs(1.5 + 0.7 + 1e-6, 1e-9));
  }
  CHECK(r.reused == 0);
  CHECK_THAT(r.predict_to_display_ms.p95, WithinAbs(1.5, 1e-9));
}

TEST_CASE("wake = fraction: the warp starts the fraction of the time from the swap to the next vblank",
          "[sim]") {
  // No delay: the warp after a swap at vblank s wakes at s + floor(f × period) (ns), and reads the pose
  // then: predict_to_display = period - floor(f × period) for every refresh.
  const double f = GENERATE(0.5, 0.9, 0.97);
  const ExperimentResult r =
      run_text("frac", kHead +
                           "[app]\nrender_time_ms = 3\nimage_count = 3\n[compositor]\nenabled = true\n"
                           "wake = \"fraction\"\nwake_fraction = " +
                           std::to_string(f) + "\nwarp_ms = 0.1\n");
  REQUIRE(r.frames.size() > 200);
  for (const DisplayedFrame& d : r.frames) {
    const TimePoint next_vblank = d.vblank;
    // the previous vblank is one 120 Hz period (8 333 333 or 8 333 334 ns) earlier
    const double period_ns = 1e9 / 120.0;
    const double expect_ms = (period_ns - std::floor(f * period_ns)) * 1e-6;
    REQUIRE_THAT(d.predict_to_display_ms, WithinAbs(expect_ms, 1.5e-6));
    REQUIRE(next_vblank > d.pose_time);
  }
  CHECK(r.presentation.late_warps == 0);
}

TEST_CASE("wake = fraction: the drawn wake-up delay has the configured mean and standard deviation",
          "[sim]") {
  // predict_to_display = (1 - f) × period - delay: its mean and σ give the delay's (about 3000 refreshes;
  // the delay's normal stays far from the swap, so nothing is truncated).
  const ExperimentResult r =
      run_text("jitter",
               "[experiment]\nduration_s = 26\nwarmup_s = 1\n[motion]\nkind = \"constant_turn\"\n"
               "[display]\nrefresh_hz = 120\n[app]\nrender_time_ms = 3\nimage_count = 3\n"
               "[compositor]\nenabled = true\nwake = \"fraction\"\nwake_fraction = 0.8\n"
               "wake_delay_ms = 0.3\nwake_jitter_ms = 0.2\nwarp_ms = 0.1\n");
  REQUIRE(r.measured == 3000);
  const double period_ms = 1000.0 / 120.0;
  // 4 standard errors of the mean (0.2 / sqrt(3000)) and of the standard deviation (0.2 / sqrt(6000)).
  CHECK_THAT(r.predict_to_display_ms.mean, WithinAbs(0.2 * period_ms - 0.3, 4 * 0.2 / std::sqrt(3000.0)));
  CHECK_THAT(r.predict_to_display_ms.stddev, WithinAbs(0.2, 4 * 0.2 / std::sqrt(6000.0)));
}

TEST_CASE("[compositor] wake's keys are refused under the other wake, and wake_fraction is in (0, 1)",
          "[config]") {
  test::ScratchDir dir("wake_keys");
  const auto load = [&](const std::string& compositor) {
    return load_experiment(
        test::write_text(dir.path() / "w.toml", "[compositor]\nenabled = true\n" + compositor));
  };
  CHECK_THROWS_WITH(load("wake = \"fraction\"\nmargin_ms = 1\n"),
                    Contains("w.toml:4:1: key 'compositor.margin_ms': unknown key"));
  CHECK_THROWS_WITH(load("wake_fraction = 0.5\n"),
                    Contains("w.toml:3:1: key 'compositor.wake_fraction': unknown key"));
  CHECK_THROWS_WITH(load("wake = \"fraction\"\nwake_fraction = 1\n"),
                    Contains("key 'compositor.wake_fraction'"));
  CHECK_THROWS_WITH(load("wake = \"fraction\"\nwake_jitter_ms = -1\n"),
                    Contains("key 'compositor.wake_jitter_ms'"));
  CHECK_THROWS_WITH(load("wake = \"sometimes\"\n"), Contains("key 'compositor.wake'"));
  CHECK_NOTHROW(
      load("wake = \"fraction\"\nwake_fraction = 0.9\nwake_delay_ms = 0.2\nwake_jitter_ms = 0.1\n"));
}
