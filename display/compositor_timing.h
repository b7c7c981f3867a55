// compositor_timing.h: when a runtime's late warp runs, and when its output reaches the panel.
// Models: a compositor that wakes `margin` before every vblank, or (wake = fraction) sleeps after each
// swap a fraction of the time to the next vblank plus a drawn delay (ILLIXR's timewarp); it samples the
// pose then, warps the newest finished frame in `warp_time` and presents it; an output done before
// vblank n is latched at n, a later one at the first vblank after it (the display acts first at equal
// times). Ignores: GPU contention between the application and the compositor, the warp's image effects.
// Source: model notes §7.4 "post-rendering image warp"; docs/models.md, "The compositor's wake-up".
#pragma once

#include <cstdint>

#include "display/panel.h"
#include "sim/core/enum_names.h"
#include "sim/core/time.h"

namespace mtp::display {

// margin: the warp starts `margin` before each vblank. fraction: after the swap (the vblank its previous
// output was latched at) the compositor sleeps `wake_fraction` of the time to the next vblank, and wakes
// late by a delay drawn from a normal (wake_delay, wake_jitter), never before the swap.
enum class CompositorWake { margin, fraction };
inline constexpr EnumNames<CompositorWake, 2> kCompositorWakeNames{
    {{CompositorWake::margin, "margin"}, {CompositorWake::fraction, "fraction"}}};

struct CompositorConfig {
  bool enabled = false;
  CompositorWake wake = CompositorWake::margin;
  Duration margin = Duration::ms(2);     // wake = margin: the warp starts this long before each vblank
  Duration warp_time = Duration::ms(1);  // the warp's duration
  double wake_fraction = 0.9;            // wake = fraction: the share of the time to the vblank slept
  Duration wake_delay = Duration::zero(), wake_jitter = Duration::zero();  // the delay's mean and σ
};

inline TimePoint warp_start(const Panel& panel, const CompositorConfig& c, std::int64_t refresh) {
  return panel.vblank_start(refresh) - c.margin;
}
// wake = fraction: the planned wake (before its drawn delay) after a swap at vblank `swap`: the swap
// plus wake_fraction of the time to the next vblank, rounded down to the nanosecond.
inline TimePoint fraction_wake(const Panel& panel, const CompositorConfig& c, std::int64_t swap) {
  const TimePoint s = panel.vblank_start(swap);
  const Duration to_next = panel.vblank_start(swap + 1) - s;
  return s +
         Duration::ns(static_cast<std::int64_t>(c.wake_fraction * static_cast<double>(to_next.count_ns())));
}
// How long before a vblank the warp is expected to start: the margin, or with wake = fraction the rest
// of the shortest period less the mean delay (at least zero); the pacer's deadline.
inline Duration expected_margin(const Panel& panel, const CompositorConfig& c) {
  if (c.wake == CompositorWake::margin) return c.margin;
  const Duration period = shortest_period(panel.config().refresh_hz);
  const Duration rest = Duration::ns(static_cast<std::int64_t>((1.0 - c.wake_fraction) *
                                                               static_cast<double>(period.count_ns()))) -
                        c.wake_delay;
  return rest > Duration::zero() ? rest : Duration::zero();
}
// The first refresh whose vblank is after `done`: the refresh that shows an output finished at `done`.
inline std::int64_t refresh_showing_output_done_at(const Panel& panel, TimePoint done) {
  return panel.clock().index_after(done);
}

}  // namespace mtp::display
