#include "display/frame_pacer.h"

#include <algorithm>
#include <stdexcept>

namespace mtp::display {

FramePacer::FramePacer(const Panel& panel, PacerConfig config) : panel_(panel), config_(config) {
  if (config_.history < 1) throw std::invalid_argument("mtpsim: frame pacer: history must be >= 1");
  render_.values.reserve(static_cast<std::size_t>(config_.history));
  compositor_.values.reserve(static_cast<std::size_t>(config_.history));
}

void FramePacer::push(History& h, Duration d) const {
  const auto capacity = static_cast<std::size_t>(config_.history);
  if (h.values.size() < capacity) {
    h.values.push_back(d);
    return;
  }
  h.values[h.next] = d;  // replaces the oldest
  h.next = (h.next + 1) % capacity;
}

Duration FramePacer::max_of(const History& h) {
  Duration m = Duration::zero();
  for (const Duration d : h.values) m = std::max(m, d);
  return m;
}

FrameTiming FramePacer::wait_frame(TimePoint now) {
  const Duration before = config_.deadline_before_vblank + config_.safety;
  // Before any measurement, assume the frame takes all the time a refresh leaves it.
  const Duration render =
      render_.values.empty() ? std::max(Duration::zero(), panel_.period(0) - before) : render_estimate();
  auto deadline = [&](std::int64_t n) { return panel_.vblank_start(n) - before; };
  // The display latches (and the compositor warps) before the application acts at equal times, so a frame
  // makes deadline(n) only when it is done strictly before it: the first refresh whose deadline is after
  // now + render, and later than the previous target.
  const TimePoint done = now + render;
  std::int64_t n = panel_.refresh_at_or_after(done + before);
  n = std::max(n, last_target_ + 1);
  while (deadline(n) <= done) ++n;
  while (n - 1 > last_target_ && deadline(n - 1) > done) --n;
  last_target_ = n;

  FrameTiming t;
  t.target_refresh = n;
  t.deadline = deadline(n);
  t.wake = std::max(now, t.deadline - render - Duration::ns(1));  // done 1 ns before the deadline
  t.display_refresh = n;
  if (config_.compositor) {
    const TimePoint warp_done =
        panel_.vblank_start(n) - config_.deadline_before_vblank + compositor_estimate();
    t.display_refresh = std::max(n, panel_.clock().index_after(warp_done));
  }
  t.predicted_display = panel_.photon_time(t.display_refresh, panel_.lines() / 2);
  return t;
}

}  // namespace mtp::display
