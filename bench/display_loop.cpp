// display_loop: the cost of the frame loop's arrangements, one simulated hour each, against the direct
// FIFO loop measured in the same run (ratio = time / baseline time).
#include <chrono>
#include <cstdio>

#include "sim/vwg_loop.h"
#include "tracking/synthetic_motion.h"

using namespace mtp;

namespace {
double seconds_of(const display::Panel& panel, const sim::LoopConfig& cfg, const tracking::MotionSource& m,
                  std::size_t& refreshes) {
  const auto t0 = std::chrono::steady_clock::now();
  const sim::LoopResult r = sim::run_vwg_loop(panel, cfg, m);
  refreshes = r.refreshes.size();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

int main() {
  const display::Panel panel(display::PanelConfig{});
  const tracking::ConstantTurn turn(100.0);
  sim::LoopConfig base;
  base.end = TimePoint::origin() + Duration::s(3600);
  struct Case {
    const char* name;
    sim::LoopConfig cfg;
  };
  Case cases[5] = {{"direct fifo (baseline)", base},
                   {"direct mailbox 3 img, 3 ms", base},
                   {"direct immediate, 5 ms", base},
                   {"compositor + pacer", base},
                   {"beam racing 8 slices", base}};
  cases[1].cfg.present_mode = display::PresentMode::mailbox;
  cases[1].cfg.image_count = 3;
  cases[1].cfg.render_time = Duration::ms(3);
  cases[2].cfg.present_mode = display::PresentMode::immediate;
  cases[2].cfg.render_time = Duration::ms(5);
  cases[3].cfg.compositor.enabled = true;
  cases[3].cfg.pacer.enabled = true;
  cases[3].cfg.image_count = 3;
  cases[4].cfg.beam_racing = true;
  cases[4].cfg.beam.slices = 8;
  double baseline = 0;
  std::printf("%-28s %10s %12s %8s\n", "arrangement", "seconds", "refreshes", "ratio");
  for (const Case& c : cases) {
    std::size_t refreshes = 0;
    const double s = seconds_of(panel, c.cfg, turn, refreshes);
    if (baseline == 0) baseline = s;
    std::printf("%-28s %10.3f %12zu %8.2f\n", c.name, s, refreshes, s / baseline);
  }
}
