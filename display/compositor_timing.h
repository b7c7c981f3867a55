// compositor_timing.h: when a runtime's late warp runs, and when its output reaches the panel.
//
// Models: a compositor that, for every refresh n, starts a late warp `margin` before vblank n, samples
// the head pose then, warps the newest frame the application has finished (an orientation warp: the
// shown image takes the warp-time orientation, model notes §7.4 "post-rendering image warp") in
// `warp_time`, and presents the result; an output done before vblank n is latched at n, a later one at
// the first vblank after it (the display acts first at equal times). Ignores: position warps, GPU
// contention between the application and the compositor, and the warp's own image effects.
#pragma once

#include <cstdint>

#include "display/panel.h"
#include "sim/core/time.h"

namespace mtp::display {

struct CompositorConfig {
  bool enabled = false;
  Duration margin = Duration::ms(2);     // the warp starts this long before each vblank (< one period)
  Duration warp_time = Duration::ms(1);  // the warp's duration
};

inline TimePoint warp_start(const Panel& panel, const CompositorConfig& c, std::int64_t refresh) {
  return panel.vblank_start(refresh) - c.margin;
}
// The first refresh whose vblank is after `done`: the refresh that shows an output finished at `done`.
inline std::int64_t refresh_showing_output_done_at(const Panel& panel, TimePoint done) {
  return panel.clock().index_after(done);
}

}  // namespace mtp::display
