// display_loop: the cost of the frame loop's arrangements against the direct FIFO loop measured in the
// same run. Each case simulates its own span (one hour, or one second for the 1 µs render, which presents
// a million frames per simulated second); rates are per wall second, and the ratios are each case's rate
// over the baseline's (events per second, simulated seconds per wall second). Events are
// LoopResult::events (queue events; beam racing: refreshes plus slices).
// Usage: display_loop [immediate_seconds]   (the simulated span of the 1 µs immediate case, default 1)
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "sim/pipeline/vwg_loop.h"
#include "tracking/synthetic_motion.h"

using namespace mtp;

namespace {
struct Run {
  double wall_s = 0;
  std::size_t refreshes = 0, frames = 0, tear_lines = 0;
  std::uint64_t events = 0;
};

Run run(const display::Panel& panel, const sim::LoopConfig& cfg, const tracking::MotionSource& m) {
  const auto t0 = std::chrono::steady_clock::now();
  const sim::LoopResult r = sim::run_vwg_loop(panel, cfg, m);
  Run out;
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.refreshes = r.refreshes.size();
  out.frames = r.frames.size();
  for (const sim::RefreshRecord& rr : r.refreshes) out.tear_lines += rr.tear_lines.size();
  out.events = r.events;
  return out;
}
}  // namespace

int main(int argc, char** argv) {
  const double immediate_s = argc > 1 ? std::atof(argv[1]) : 1.0;
  if (!(immediate_s > 0)) {
    std::fprintf(stderr, "usage: display_loop [immediate_seconds > 0]\n");
    return 2;
  }
  const display::Panel panel(display::PanelConfig{});  // 90 Hz, 1200 lines
  const tracking::ConstantTurn turn(100.0);
  sim::LoopConfig base;
  base.end = TimePoint::origin() + Duration::s(3600);
  struct Case {
    const char* name;
    sim::LoopConfig cfg;
  };
  Case cases[6] = {{"direct fifo (baseline)", base}, {"direct mailbox 3 img, 3 ms", base},
                   {"direct immediate, 5 ms", base}, {"direct immediate, 1 us", base},
                   {"compositor + pacer", base},     {"beam racing 8 slices", base}};
  cases[1].cfg.present_mode = display::PresentMode::mailbox;
  cases[1].cfg.image_count = 3;
  cases[1].cfg.render_time = Duration::ms(3);
  cases[2].cfg.present_mode = display::PresentMode::immediate;
  cases[2].cfg.render_time = Duration::ms(5);
  // A swap every microsecond: ~11k presents per refresh, up to one tear per line (1199 per refresh).
  cases[3].cfg.present_mode = display::PresentMode::immediate;
  cases[3].cfg.render_time = Duration::us(1);
  cases[3].cfg.end = TimePoint::origin() + Duration::from_seconds(immediate_s);
  cases[4].cfg.compositor.enabled = true;
  cases[4].cfg.pacer.enabled = true;
  cases[4].cfg.image_count = 3;
  cases[5].cfg.beam_racing = true;
  cases[5].cfg.beam.slices = 8;
  double base_events_rate = 0, base_sim_rate = 0;
  std::printf("%-28s %8s %8s %10s %10s %11s %12s %10s %8s %8s\n", "arrangement", "sim s", "wall s",
              "refreshes", "tear lines", "events", "events/s", "sim s/s", "ev ratio", "sim ratio");
  for (const Case& c : cases) {
    const Run r = run(panel, c.cfg, turn);
    const double sim_s = (c.cfg.end - TimePoint::origin()).seconds();
    const double events_rate = static_cast<double>(r.events) / r.wall_s, sim_rate = sim_s / r.wall_s;
    if (base_sim_rate == 0) {
      base_events_rate = events_rate;
      base_sim_rate = sim_rate;
    }
    std::printf("%-28s %8.1f %8.3f %10zu %10zu %11llu %12.4g %10.4g %8.3f %8.3g\n", c.name, sim_s, r.wall_s,
                r.refreshes, r.tear_lines, static_cast<unsigned long long>(r.events), events_rate, sim_rate,
                events_rate / base_events_rate, sim_rate / base_sim_rate);
  }
}
