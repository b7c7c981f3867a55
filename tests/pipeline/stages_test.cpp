// The pipeline's stages: the application never sees ground truth after the time it asks, the streamed
// presentation counts equal the batch ones, the render cost stage draws what it states, and the warps
// show the poses they state.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <vector>

#include "display/presentation_stats.h"
#include "sim/pipeline/render_cost.h"
#include "sim/pipeline/vwg_loop.h"
#include "test_support.h"
#include "tracking/ideal_tracker.h"
#include "tracking/synthetic_motion.h"

using namespace mtp;
using namespace mtp::sim;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

display::PanelConfig panel_90hz() {
  display::PanelConfig c;
  c.refresh_hz = 90;
  c.vblank = Duration::ms(1);
  c.rows = 1200;
  return c;
}

// The truth until `cut`, garbage (a wild spin) after it.
class CutTruth final : public tracking::MotionSource {
 public:
  CutTruth(const tracking::MotionSource& real, TimePoint cut) : real_(real), cut_(cut) {}
  tracking::PoseSample pose_at(TimePoint t) const override {
    if (t <= cut_) return real_.pose_at(t);
    tracking::PoseSample s;
    s.pose.orientation = quat_from_axis_angle({1, 0, 0}, 1e3 * t.seconds());
    s.pose.position = {1e3, -1e3, 7};
    return s;
  }
  std::string describe() const override { return "cut"; }

 private:
  const tracking::MotionSource& real_;
  TimePoint cut_;
};

// A head sliding sideways at 0.5 m/s while turning at 30 deg/s.
class Sliding final : public tracking::MotionSource {
 public:
  tracking::PoseSample pose_at(TimePoint t) const override {
    tracking::PoseSample s;
    s.pose.orientation = quat_from_axis_angle({0, 1, 0}, deg_to_rad(30.0) * t.seconds());
    s.pose.position = {0.5 * t.seconds(), 0, 0};
    return s;
  }
  std::string describe() const override { return "sliding"; }
};

LoopResult run_with(const tracking::MotionSource& truth, const LoopConfig& cfg, WarpKind warp_kind,
                    const Viewpoints& viewpoints = {}) {
  const display::Panel panel(panel_90hz());
  tracking::IdealTracker tracker(truth, {});
  tracking::HoldPredictor none;
  FixedRenderCost cost(cfg.render_time);
  const auto warp = make_warp(warp_kind, viewpoints);
  return run_vwg_loop(panel, cfg, Stages{tracker, none, cost, *warp});
}

}  // namespace

TEST_CASE("No stage on the application side sees ground truth after the time it asks", "[pipeline]") {
  const bool compositor = GENERATE(false, true);
  const WarpKind warp = GENERATE(WarpKind::orientation, WarpKind::scanout_blend);
  const tracking::ConstantTurn turn(120.0);
  const TimePoint cut = TimePoint::from_seconds(0.5);
  const CutTruth garbage(turn, cut);
  LoopConfig cfg;
  cfg.end = TimePoint::from_seconds(1.0);
  cfg.compositor.enabled = compositor;
  cfg.pacer.enabled = true;
  const LoopResult a = run_with(turn, cfg, warp), b = run_with(garbage, cfg, warp);
  REQUIRE(a.frames.size() == b.frames.size());
  REQUIRE(a.refreshes.size() == b.refreshes.size());
  std::size_t compared = 0;
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    if (a.frames[i].pose_sample > cut) break;
    // Predicted for a display time after the cut, yet identical: only reports sampled by now were used.
    REQUIRE(a.frames[i].render_pose.orientation == b.frames[i].render_pose.orientation);
    REQUIRE(a.frames[i].use.sensor == b.frames[i].use.sensor);
    ++compared;
  }
  CHECK(compared > 30);
  for (std::size_t i = 0; i < a.refreshes.size(); ++i)
    for (std::size_t k = 0; k < a.refreshes[i].bands.size(); ++k) {
      const ShownBand& x = a.refreshes[i].bands[k];
      if (x.frame_id < 0 || x.pose_time > cut) continue;
      REQUIRE(x.shown.first.orientation == b.refreshes[i].bands[k].shown.first.orientation);
      REQUIRE(x.shown.last.orientation == b.refreshes[i].bands[k].shown.last.orientation);
    }
  // And the garbage does show after the cut (the check above could not pass by accident).
  CHECK(a.frames.back().render_pose.orientation != b.frames.back().render_pose.orientation);
}

TEST_CASE("Streamed presentation counts equal the batch counts over the same refreshes", "[pipeline]") {
  const display::PresentMode mode =
      GENERATE(display::PresentMode::fifo, display::PresentMode::mailbox, display::PresentMode::immediate);
  const double mean_ms = GENERATE(3.0, 9.0, 13.0, 25.0);
  const display::Panel panel(panel_90hz());
  const tracking::ConstantTurn turn(50.0);
  tracking::IdealTracker tracker(turn, {});
  tracking::HoldPredictor none;
  RandomRenderCost cost(RenderCostDistribution::log_normal, Duration::from_seconds(mean_ms * 1e-3),
                        Duration::from_seconds(mean_ms * 0.4e-3), Duration::us(100), RandomStream(7));
  const auto warp = make_warp(WarpKind::none);
  LoopConfig cfg;
  cfg.end = TimePoint::from_seconds(3);
  cfg.present_mode = mode;
  cfg.image_count = 3;
  const LoopResult r = run_vwg_loop(panel, cfg, Stages{tracker, none, cost, *warp});
  std::vector<display::ScreenRefresh> screen;
  for (const RefreshRecord& rr : r.refreshes) {
    display::ScreenRefresh s;
    s.refresh = rr.refresh;
    s.tear_lines = rr.tear_lines;
    for (const ShownBand& b : rr.bands) s.bands.push_back({b.line_begin, b.line_end, b.frame_id});
    screen.push_back(s);
  }
  std::vector<std::int64_t> ids;
  for (const FrameRecord& f : r.frames) ids.push_back(f.frame_id);
  const display::PresentationStats batch = display::presentation_stats(screen, ids);
  const display::PresentationStats& streamed = r.presentation.stats;
  CHECK(streamed.refreshes == batch.refreshes);
  CHECK(streamed.repeated_refreshes == batch.repeated_refreshes);
  CHECK(streamed.torn_refreshes == batch.torn_refreshes);
  CHECK(streamed.tear_lines == batch.tear_lines);
  CHECK(streamed.frames_presented == batch.frames_presented);
  CHECK(streamed.frames_shown == batch.frames_shown);
  CHECK(streamed.frames_dropped == batch.frames_dropped);
  CHECK(streamed.frames_pending == batch.frames_pending);
  CHECK(streamed.display_periods_max == batch.display_periods_max);
  CHECK(streamed.cadence_changes == batch.cadence_changes);
  CHECK_THAT(streamed.display_periods_mean, WithinAbs(batch.display_periods_mean, 1e-12));
  CHECK_THAT(streamed.display_periods_stddev, WithinAbs(batch.display_periods_stddev, 1e-9));
  // Variable render times reach the presentation: some frames miss (repeats or drops) at these means.
  if (mean_ms > 10.0) CHECK(batch.repeated_refreshes + batch.frames_dropped > 0);
}

TEST_CASE("Normal and log-normal render costs have the stated mean and spread and never go below min",
          "[pipeline]") {
  const auto kind = GENERATE(RenderCostDistribution::normal, RenderCostDistribution::log_normal);
  const Duration mean = Duration::ms(8), sd = Duration::ms(2), min = Duration::ms(1);
  RandomRenderCost cost(kind, mean, sd, min, RandomStream(42));
  const int n = 200000;
  double sum = 0, sum2 = 0, lowest = 1e9;
  for (int i = 0; i < n; ++i) {
    const double v = cost.frame_time(i).millis();
    sum += v;
    sum2 += v * v;
    lowest = std::min(lowest, v);
  }
  const double m = sum / n, s = std::sqrt(sum2 / n - m * m);
  // The truncation at 1 ms (3.5 sd below the mean) moves the normal's moments by under 0.1 %.
  CHECK_THAT(m, WithinRel(8.0, 0.01));
  CHECK_THAT(s, WithinRel(2.0, 0.02));
  CHECK(lowest >= 1.0);
  CHECK_THROWS_AS(RandomRenderCost(kind, Duration::ms(1), sd, Duration::ms(1), RandomStream(1)),
                  std::invalid_argument);
}

TEST_CASE("A mixture render cost's draws follow its closed-form CDF, and its quantiles invert it",
          "[pipeline]") {
  // The test's own CDF of the two normals, truncated at 1 µs (draws below are redrawn).
  const double p = GENERATE(0.0, 0.05, 0.17);
  const double mean = 3.3, body_sd = 0.4, long_mean = 11.0, long_sd = 2.0;
  const double body_mean = (mean - p * long_mean) / (1 - p);
  const auto raw = [&](double t) {
    const auto phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
    return (1 - p) * phi((t - body_mean) / body_sd) + p * phi((t - long_mean) / long_sd);
  };
  const auto cdf = [&](double t) { return (raw(t) - raw(1e-3)) / (1 - raw(1e-3)); };
  RenderTimeMixture m{Duration::from_seconds(mean * 1e-3), Duration::from_seconds(body_sd * 1e-3),
                      Duration::from_seconds(long_mean * 1e-3), Duration::from_seconds(long_sd * 1e-3), p};
  MixtureRenderCost cost(m, RandomStream(7));
  CHECK_THAT(cost.mean().millis(), WithinAbs(mean, 1e-9));
  const int n = 100000;
  std::vector<double> v(n);
  double sum = 0;
  for (int i = 0; i < n; ++i) sum += v[i] = cost.frame_time(i).millis();
  std::sort(v.begin(), v.end());
  // DKW: the empirical CDF is within sqrt(ln(2/a) / 2n) of the true one everywhere, but with probability a
  // (1e-6 here): 0.0085.
  const double dkw = std::sqrt(std::log(2 / 1e-6) / (2.0 * n));
  for (double q : {0.05, 0.25, 0.5, 0.75, 0.85, 0.9, 0.95, 0.99}) {
    INFO("p " << p << " q " << q);
    CHECK(std::abs(cdf(v[static_cast<std::size_t>(q * n)]) - q) < dkw);
    // quantile() inverts the CDF (to the nanosecond: the CDF rises under 1 per ms).
    CHECK_THAT(cdf(m.quantile(q).millis()), WithinAbs(q, 2e-6));
  }
  // The mean: 4 standard errors (σ of the mixture under 3.5 ms).
  CHECK_THAT(sum / n, WithinAbs(mean, 4 * 3.5 / std::sqrt(double(n))));
  // A body mean below 1 µs is refused.
  m.long_share = 0.5;
  CHECK_THROWS_AS(MixtureRenderCost(m, RandomStream(1)), std::invalid_argument);
}

TEST_CASE("An empirical render cost replays its file in order or draws from it", "[pipeline]") {
  test::ScratchDir dir("render_cost");
  const auto file = dir.path() / "times.csv";
  std::ofstream(file) << "# measured\nframe,gpu_ms\n0,5.5\n1,7.25\n2,11\n";
  const EmpiricalFrameTimes t = read_frame_times(file, "gpu_ms");
  REQUIRE(t.times.size() == 3);
  EmpiricalRenderCost seq(t, true, RandomStream(1));
  CHECK(seq.frame_time(0) == Duration::us(5500));
  CHECK(seq.frame_time(1) == Duration::us(7250));
  CHECK(seq.frame_time(5) == Duration::ms(11));
  CHECK(seq.mean() == Duration::ns(7'916'667));
  EmpiricalRenderCost drawn(t, false, RandomStream(1));
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 3000; ++i) {
    const Duration d = drawn.frame_time(i);
    counts[d == Duration::us(5500) ? 0 : d == Duration::us(7250) ? 1 : 2]++;
  }
  for (int c : counts) CHECK(c > 850);
  std::ofstream(dir.path() / "bad.csv") << "5\n-2\n";
  CHECK_THROWS_WITH(read_frame_times(dir.path() / "bad.csv", ""),
                    Contains("bad.csv:2:") && Contains("outside"));
  CHECK_THROWS_WITH(read_frame_times(file, "cpu_ms"), Contains("no column 'cpu_ms'"));
  CHECK_THROWS_WITH(read_frame_times(file, ""), Contains("[render_cost] column"));
}

TEST_CASE("The positional warp shows the newer position as well, the orientation warp keeps the frame's",
          "[pipeline]") {
  const Sliding slide;
  LoopConfig cfg;
  cfg.end = TimePoint::from_seconds(1.0);
  cfg.compositor.enabled = true;
  const WarpKind kind = GENERATE(WarpKind::orientation, WarpKind::positional);
  const LoopResult r = run_with(slide, cfg, kind);
  std::size_t checked = 0;
  for (const RefreshRecord& rr : r.refreshes)
    for (const ShownBand& b : rr.bands) {
      if (b.frame_id < 0 || !b.shown.use.tracked) continue;
      // The ideal tracker's report is the truth at its sample time; `none` holds it.
      const Pose at_read = slide.pose_at(b.shown.use.sensor).pose;
      REQUIRE(b.shown.first.orientation == at_read.orientation);
      const Pose rendered = slide.pose_at(r.frames[static_cast<std::size_t>(b.frame_id)].use.sensor).pose;
      const Vec3 expect = kind == WarpKind::positional ? at_read.position : rendered.position;
      REQUIRE(b.shown.first.position == expect);
      ++checked;
    }
  CHECK(checked > 50);
}

TEST_CASE("Several viewpoints: the one nearest the newer pose is shown, at their render cost", "[pipeline]") {
  // A 100 deg/s yaw turn: by the photons the head has turned on by about speed x frame age; of three
  // viewpoints spread by about that, the turned one is nearest and the error shrinks.
  const tracking::ConstantTurn turn(100.0);
  LoopConfig cfg;
  cfg.end = TimePoint::from_seconds(1.0);
  cfg.compositor.enabled = true;
  cfg.render_time = Duration::ms(4);
  const LoopResult held = run_with(turn, cfg, WarpKind::none);
  Viewpoints v;
  v.count = 3;
  v.spread_deg = 2.0;
  cfg.views_per_frame = v.count;
  const LoopResult picked = run_with(turn, cfg, WarpKind::nearest_viewpoint, v);
  for (const FrameRecord& f : picked.frames) REQUIRE(f.render_done - f.start == Duration::ms(12));
  const std::vector<Quat> turns = viewpoint_turns(v);
  REQUIRE(turns.size() == 3);
  double err_held = 0, err_picked = 0;
  std::size_t n_held = 0, n_picked = 0, turned = 0;
  const auto error_of = [&](const LoopResult& r, double& sum, std::size_t& n, bool check) {
    for (const RefreshRecord& rr : r.refreshes)
      for (const ShownBand& b : rr.bands) {
        if (b.frame_id < 0 || !b.shown.use.tracked) continue;
        const Quat rendered = r.frames[static_cast<std::size_t>(b.frame_id)].render_pose.orientation;
        if (check) {
          // The shown orientation is one of the rendered viewpoints.
          double nearest = 1e9;
          for (const Quat& t : turns)
            nearest = std::min(nearest, angle_between(b.shown.first.orientation, rendered * t));
          REQUIRE(nearest < 1e-12);
          turned += angle_between(b.shown.first.orientation, rendered) > 1e-9;
        }
        const TimePoint photon = TimePoint::origin() + Duration::from_seconds(rr.vblank.seconds() + 0.005);
        sum += angle_between(b.shown.first.orientation, turn.pose_at(photon).pose.orientation);
        ++n;
      }
  };
  error_of(held, err_held, n_held, false);
  error_of(picked, err_picked, n_picked, true);
  INFO("mean error: held " << rad_to_deg(err_held / n_held) << " deg, nearest of 3 "
                           << rad_to_deg(err_picked / n_picked) << " deg; " << turned
                           << " bands showed a turned viewpoint");
  CHECK(turned > 10);
  CHECK(err_picked / n_picked < 0.8 * (err_held / n_held));
  CHECK_THROWS_AS(viewpoint_turns({4, 1.0}), std::invalid_argument);
}

namespace {
// A cost model with hand-picked coefficients for 1 and 2 threads (ms per unit, kCostTermNames' order).
std::shared_ptr<const render::CostModel> hand_model() {
  render::CostModel m;
  m.by_threads.push_back({1, {0.5, 1e-6, 2e-5, 4e-5, 6e-6, 3e-6, 2e-6}, {}});
  m.by_threads.push_back({2, {0.7, 8e-7, 1e-5, 2e-5, 3e-6, 1.5e-6, 1e-6}, {}});
  return std::make_shared<const render::CostModel>(m);
}
}  // namespace

TEST_CASE("A raster-model render cost is the model's prediction for its scene, per image", "[pipeline]") {
  RasterCostScene scene;
  scene.eye = {100000, 50000, 1080.0 * 1200, 0.7 * 1080 * 1200, 4, true, 1};
  scene.images = 2;
  RasterModelRenderCost cost(hand_model(), scene, 0.0, RandomStream(3), "hand.json");
  // By hand: 0.5 + 1e-6·4·1296000 + 2e-5·1e5 + 4e-5·5e4 + (6e-6 + 3e-6 + 2e-6)·907200 ms per image.
  const double per_image = 0.5 + 5.184 + 2.0 + 2.0 + 11e-6 * 907200;
  CHECK_THAT(cost.mean().millis(), WithinAbs(2 * per_image, 1e-6));
  CHECK(cost.frame_time(0) == cost.mean());
  CHECK(cost.frame_time(99) == cost.mean());
  CHECK_THAT(cost.describe(), Contains("hand.json") && Contains("100000 triangles"));
  scene.eye.threads = 3;
  CHECK_THROWS_WITH(RasterModelRenderCost(hand_model(), scene, 0.0, RandomStream(3)),
                    Contains("fitted: 1, 2"));
}

TEST_CASE("A raster-model render cost with jitter varies about the prediction with the stated spread",
          "[pipeline]") {
  RasterCostScene scene;
  scene.eye = {10000, 5000, 1080.0 * 1200, 0.5 * 1080 * 1200, 1, false, 2};
  const double sigma = 0.1;
  RasterModelRenderCost cost(hand_model(), scene, sigma, RandomStream(11));
  const double mean = cost.mean().millis();
  const int n = 100000;
  double sum = 0, sum_log = 0, sum_log2 = 0;
  for (int i = 0; i < n; ++i) {
    const double v = cost.frame_time(i).millis();
    sum += v;
    sum_log += std::log(v / mean);
    sum_log2 += std::log(v / mean) * std::log(v / mean);
  }
  CHECK_THAT(sum / n, WithinRel(mean, 0.002));
  const double m = sum_log / n;
  CHECK_THAT(std::sqrt(sum_log2 / n - m * m), WithinRel(sigma, 0.01));
  RasterModelRenderCost again(hand_model(), scene, sigma, RandomStream(11));
  CHECK(again.frame_time(0) ==
        RasterModelRenderCost(hand_model(), scene, sigma, RandomStream(11)).frame_time(0));
}
