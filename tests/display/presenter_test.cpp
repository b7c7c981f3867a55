// Present modes against closed forms: double and triple buffering latency below and above one period,
// repeated and dropped frames, the tear line of an immediate swap, mailbox versus FIFO.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "display/display_test_support.h"
#include "display/presentation_stats.h"
#include "display/presenter.h"
#include "sim/core/random.h"

using namespace mtp;
using namespace mtp::display;
using Catch::Matchers::WithinAbs;

using mtp::display::test_support::panel_100hz;

namespace {

PanelConfig panel_90hz() {
  PanelConfig c;
  c.refresh_hz = 90.0;
  c.vblank = 1_ms;
  c.rows = 1200;
  return c;
}

// An application rendering back to back for `render`, blocking on acquire until the next vblank.
// Returns each frame's start time; frame ids are 0, 1, 2, ...
std::vector<TimePoint> run_app(Presenter& p, Duration render, std::int64_t refreshes) {
  const Panel& panel = p.panel();
  const TimePoint end = panel.vblank_start(refreshes - 1);
  std::vector<TimePoint> starts;
  TimePoint t = panel.vblank_start(0);
  std::int64_t id = 0;
  while (t + render < end) {
    const std::optional<int> image = p.acquire(t);
    if (!image) {
      t = panel.vblank_start(panel.clock().index_after(t));  // blocked until a vblank frees one
      continue;
    }
    starts.push_back(t);
    t += render;
    p.present(t, *image, id++);
  }
  p.advance_to(end);
  return starts;
}

}  // namespace

TEST_CASE("Double buffering shows a frame rendered within a period one period after its start", "[display]") {
  const Panel panel(panel_90hz());
  Presenter p(panel, {PresentMode::fifo, 2});
  const std::vector<TimePoint> starts = run_app(p, 8_ms, 200);
  REQUIRE(p.frames().size() > 150);
  for (std::size_t i = 0; i + 1 < p.frames().size(); ++i) {
    const PresentedFrame& f = p.frames()[i];
    REQUIRE(f.first_refresh >= 1);
    // From the third frame on (two images start free), it starts when the vblank that shows the previous
    // frame frees an image, and shows at the next vblank.
    if (i >= 2) CHECK(starts[i] == panel.vblank_start(f.first_refresh - 1));
    CHECK(f.first_refresh == static_cast<std::int64_t>(i) + 1);
    CHECK(f.refreshes_shown == 1);
  }
}

TEST_CASE("Triple buffering adds a period of latency when rendering takes less than a period", "[display]") {
  const Panel panel(panel_90hz());
  Presenter p(panel, {PresentMode::fifo, 3});
  const std::vector<TimePoint> starts = run_app(p, 8_ms, 200);
  for (std::size_t i = 8; i + 2 < p.frames().size(); ++i) {
    const PresentedFrame& f = p.frames()[i];
    // Steady state: starts at a vblank, waits a period in the queue, shows at the vblank after next.
    CHECK(starts[i] == panel.vblank_start(f.first_refresh - 2));
    CHECK(f.refreshes_shown == 1);
  }
  CHECK(presentation_stats(p).repeated_refreshes == 0);
}

TEST_CASE("Rendering 1.5 periods: double buffering halves the frame rate at two periods of latency",
          "[display]") {
  const Panel panel(panel_90hz());
  Presenter p(panel, {PresentMode::fifo, 2});
  const std::int64_t refreshes = 300;
  const std::vector<TimePoint> starts = run_app(p, 16'666'667_ns, refreshes);
  for (std::size_t i = 0; i + 1 < p.frames().size(); ++i) {
    const PresentedFrame& f = p.frames()[i];
    CHECK(f.first_refresh == 2 * static_cast<std::int64_t>(i) + 2);
    if (i >= 2) CHECK(starts[i] == panel.vblank_start(f.first_refresh - 2));
  }
  // Frame i shows on refreshes 2i+2 and 2i+3: every other refresh from 3 on repeats.
  const PresentationStats s = presentation_stats(p);
  CHECK(s.refreshes == refreshes);
  CHECK(s.repeated_refreshes == (refreshes - 2) / 2);
  CHECK(s.frames_dropped == 0);
  CHECK(s.display_periods_max == 2);
  CHECK(s.cadence_changes == 0);
}

TEST_CASE("Rendering 1.5 periods: triple buffering renders back to back and judders 2 1 2 1", "[display]") {
  const Panel panel(panel_90hz());
  Presenter p(panel, {PresentMode::fifo, 3});
  const std::int64_t refreshes = 300;
  const Duration r = 16'666'667_ns;
  const std::vector<TimePoint> starts = run_app(p, r, refreshes);
  // Closed form: frame i starts at i*r, presents at (i+1)*r, shows from the first vblank after that.
  std::vector<std::int64_t> latch;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    CHECK(starts[i] == TimePoint::origin() + r * static_cast<std::int64_t>(i));
    latch.push_back(panel.clock().index_after(TimePoint::origin() + r * static_cast<std::int64_t>(i + 1)));
    if (latch.back() < refreshes) CHECK(p.frames()[i].first_refresh == latch.back());
  }
  // Frame i is on screen from latch[i] to latch[i+1]; the last one shown, cut off by the end of the run,
  // is left out of the judder statistics.
  std::int64_t shown = 0, cadence_changes = 0;
  int previous = -1, longest = 0;
  for (std::size_t i = 0; i < latch.size() && latch[i] < refreshes; ++i) {
    ++shown;
    if (i + 1 >= latch.size() || latch[i + 1] >= refreshes) continue;
    const int periods = static_cast<int>(latch[i + 1] - latch[i]);
    if (previous >= 0 && periods != previous) ++cadence_changes;
    previous = periods;
    longest = std::max(longest, periods);
  }
  const PresentationStats s = presentation_stats(p);
  CHECK(s.frames_shown == shown);
  CHECK(s.frames_dropped == 0);
  CHECK(s.repeated_refreshes == (refreshes - latch[0]) - shown);  // every refresh that latched nothing
  CHECK(s.display_periods_max == 2);
  CHECK(longest == 2);
  CHECK(s.cadence_changes == cadence_changes);
  CHECK(cadence_changes > shown / 2);  // 2, 1, 2, 1, ...
  CHECK_THAT(s.display_periods_mean, WithinAbs(1.5, 0.02));
  CHECK_THAT(s.display_periods_stddev, WithinAbs(0.5, 0.02));
}

TEST_CASE("Judder leaves out the last shown frame, whose time on screen the end of the run cuts off",
          "[display]") {
  // Every frame is shown for exactly 2 periods; the run ends one refresh into the last frame's two.
  std::vector<ScreenRefresh> refreshes;
  const std::int64_t frames = GENERATE(1, 2, 5);
  for (std::int64_t n = 0; n < 2 * frames - 1; ++n)
    refreshes.push_back({n, {{0, 100, n / 2}}, {}, n % 2 == 0});
  std::vector<std::int64_t> presented;
  for (std::int64_t k = 0; k < frames + 1; ++k) presented.push_back(k);  // the last one never shown: pending
  const PresentationStats s = presentation_stats(refreshes, presented);
  CHECK(s.frames_shown == frames);
  CHECK(s.frames_pending == 1);
  CHECK(s.frames_dropped == 0);
  CHECK(s.repeated_refreshes == frames - 1);
  CHECK(s.cadence_changes == 0);  // 2, 2, ..., 2 (not ..., 2, 1)
  CHECK(s.display_periods_max == (frames > 1 ? 2 : 0));
  CHECK(s.display_periods_mean == (frames > 1 ? 2.0 : 0.0));
  CHECK(s.display_periods_stddev == 0.0);
}

TEST_CASE("Streamed as they happen, frames and refreshes count what the whole sequence counts", "[display]") {
  // Frames shown for 1, 2 or 3 periods by a fixed pattern, one never shown (dropped), the last pending;
  // each frame is presented just before the first refresh that shows it, as a live run feeds the counter.
  const int pattern[] = {1, 2, 0, 3, 1, 1, 2, 0, 2, 1};
  std::vector<ScreenRefresh> refreshes;
  std::vector<std::int64_t> presented;
  PresentationCounter live;
  std::int64_t n = 0;
  for (std::int64_t id = 0; id < 10; ++id) {
    presented.push_back(id);
    live.add_presented(id);
    for (int k = 0; k < pattern[id]; ++k, ++n) {
      refreshes.push_back({n, {{0, 100, id}}, {}, k == 0});
      live.add_refresh(refreshes.back());
    }
  }
  presented.push_back(10);
  live.add_presented(10);
  const PresentationStats whole = presentation_stats(refreshes, presented), streamed = live.finish();
  CHECK(streamed.frames_shown == 8);
  CHECK(streamed.frames_dropped == 2);
  CHECK(streamed.frames_pending == 1);
  CHECK(streamed.repeated_refreshes == n - 8);
  // Judged: every shown frame but the last (1): 1, 2, 3, 1, 1, 2, 2; cadence changes between them: 4.
  CHECK(streamed.cadence_changes == 4);
  CHECK_THAT(streamed.display_periods_mean, WithinAbs(12.0 / 7.0, 1e-12));
  CHECK(streamed.display_periods_max == 3);
  CHECK(whole.frames_shown == streamed.frames_shown);
  CHECK(whole.frames_dropped == streamed.frames_dropped);
  CHECK(whole.frames_pending == streamed.frames_pending);
  CHECK(whole.repeated_refreshes == streamed.repeated_refreshes);
  CHECK(whole.cadence_changes == streamed.cadence_changes);
  CHECK(whole.display_periods_mean == streamed.display_periods_mean);
  CHECK(whole.display_periods_stddev == streamed.display_periods_stddev);
}

TEST_CASE("Acquire blocks under double buffering until a vblank releases the image on screen", "[display]") {
  const Panel panel(panel_100hz());
  Presenter p(panel, {PresentMode::fifo, 2});
  const int a = *p.acquire(TimePoint::origin() + 1_ms);
  p.present(TimePoint::origin() + 3_ms, a, 0);
  const int b = *p.acquire(TimePoint::origin() + 3_ms);
  p.present(TimePoint::origin() + 5_ms, b, 1);
  CHECK_FALSE(p.acquire(TimePoint::origin() + 5_ms));
  CHECK_FALSE(p.acquire(TimePoint::origin() + 10_ms));  // vblank 1 latches frame 0; nothing on screen before
  CHECK(p.front_frame() == 0);
  CHECK_FALSE(p.acquire(TimePoint::origin() + 19'999'999_ns));
  CHECK(p.acquire(TimePoint::origin() + 20_ms) == a);  // vblank 2 latches frame 1 and frees frame 0's image
}

TEST_CASE("Vsync off tears a refresh at the first line read after the swap", "[display]") {
  const Panel panel(panel_100hz());
  Presenter p(panel, {PresentMode::immediate, 2});
  const TimePoint s = panel.scanout_start(1);
  int img = *p.acquire(panel.vblank_start(1) + 500_us);
  p.present(panel.vblank_start(1) + 500_us, img, 10);  // in the vblank: refresh 1 shows it whole
  img = *p.acquire(s + 3200_us);                       // immediate never blocks with 2 images
  p.present(s + 3200_us, img, 11);                     // 3.2 ms into the scanout: 10 µs slots -> line 320
  img = *p.acquire(s + 6'000'001_ns);
  p.present(s + 6'000'001_ns, img, 12);  // line 599 was read at 5.995 ms, line 600 at 6.005 ms
  p.advance_to(panel.vblank_start(2));
  REQUIRE(p.refreshes().size() == 3);
  const ScreenRefresh& r = p.refreshes()[1];
  REQUIRE(r.bands.size() == 3);
  CHECK(r.bands[0].line_begin == 0);
  CHECK(r.bands[0].line_end == 320);
  CHECK(r.bands[0].frame_id == 10);
  CHECK(r.bands[1].line_begin == 320);
  CHECK(r.bands[1].line_end == 600);
  CHECK(r.bands[1].frame_id == 11);
  CHECK(r.bands[2].line_begin == 600);
  CHECK(r.bands[2].line_end == 800);
  CHECK(r.bands[2].frame_id == 12);
  CHECK(r.tear_lines == std::vector<int>{320, 600});
  const ScreenRefresh& next = p.refreshes()[2];
  REQUIRE(next.bands.size() == 1);
  CHECK(next.bands[0].frame_id == 12);
  CHECK(next.tear_lines.empty());
  const PresentationStats st = presentation_stats(p);
  CHECK(st.torn_refreshes == 1);
  CHECK(st.tear_lines == 2);
}

TEST_CASE("Vsync off drops a frame swapped out before the beam read any of its lines", "[display]") {
  const Panel panel(panel_100hz());
  Presenter p(panel, {PresentMode::immediate, 2});
  const TimePoint s = panel.scanout_start(0);
  int img = *p.acquire(s + 1_ms);
  p.present(s + 1_ms, img, 0);
  img = *p.acquire(s + 1001_us);
  p.present(s + 1001_us, img, 1);  // in line 100's slot, before its read at 1.005 ms
  img = *p.acquire(s + 1003_us);
  p.present(s + 1003_us, img, 2);  // replaces frame 1 before any line showed it
  p.advance_to(panel.vblank_start(1));
  const ScreenRefresh& r = p.refreshes()[0];
  REQUIRE(r.bands.size() == 2);
  CHECK(r.bands[0].frame_id == -1);  // nothing was presented before
  CHECK(r.bands[1].line_begin == 100);
  CHECK(r.bands[1].frame_id == 2);
  CHECK(r.tear_lines == std::vector<int>{100});
  CHECK(p.frames()[0].refreshes_shown == 0);
  CHECK(p.frames()[1].refreshes_shown == 0);
  CHECK(presentation_stats(p).frames_dropped == 2);
}

TEST_CASE("Vsync off with a present every microsecond shows on each line the newest frame before its read",
          "[display]") {
  // 100 Hz, 10 µs line slots: line l of refresh n is read at (10000 n + 2005 + 10 l) µs; frame k is
  // presented at (k + 1) µs. The display reads first at equal times, so line l shows frame
  // 10000 n + 2003 + 10 l, the bands are the 800 lines and every line but the first is a tear line.
  const Panel panel(panel_100hz());
  Presenter p(panel, {PresentMode::immediate, 2});
  const TimePoint end = TimePoint::origin() + 20_ms;
  std::int64_t id = 0;
  for (TimePoint t = TimePoint::origin() + 1_us; t < end; t += 1_us) {
    const std::optional<int> image = p.acquire(t);
    REQUIRE(image);  // immediate never blocks with 2 images
    p.present(t, *image, id++);
  }
  p.advance_to(end);
  REQUIRE(p.refreshes().size() == 3);
  const std::int64_t presented = id;
  std::vector<std::int64_t> shown_in(static_cast<std::size_t>(presented), -1);
  for (std::int64_t n = 0; n < 2; ++n) {
    const ScreenRefresh& r = p.refreshes()[static_cast<std::size_t>(n)];
    REQUIRE(r.bands.size() == 800);
    REQUIRE(r.tear_lines.size() == 799);
    for (int l = 0; l < 800; ++l) {
      const std::int64_t k = 10000 * n + 2003 + 10 * l;
      CHECK(r.bands[static_cast<std::size_t>(l)].line_begin == l);
      CHECK(r.bands[static_cast<std::size_t>(l)].line_end == l + 1);
      CHECK(r.bands[static_cast<std::size_t>(l)].frame_id == k);
      if (l > 0) CHECK(r.tear_lines[static_cast<std::size_t>(l - 1)] == l);
      shown_in[static_cast<std::size_t>(k)] = n;
    }
  }
  // Refresh 2 starts at the end with the last frame (presented at 19999 µs) on every line.
  REQUIRE(p.refreshes()[2].bands.size() == 1);
  CHECK(p.refreshes()[2].bands[0].frame_id == presented - 1);
  shown_in.back() = 2;
  for (const PresentedFrame& f : p.frames()) {
    const std::int64_t n = shown_in[static_cast<std::size_t>(f.frame_id)];
    CHECK(f.refreshes_shown == (n >= 0 ? 1 : 0));
    CHECK(f.first_refresh == n);
  }
  const PresentationStats st = presentation_stats(p);
  CHECK(st.frames_presented == 19999);
  CHECK(st.frames_shown == 2 * 800 + 1);
  CHECK(st.frames_dropped == 19999 - st.frames_shown);
  CHECK(st.tear_lines == 2 * 799);
  CHECK(st.torn_refreshes == 2);
}

TEST_CASE("Mailbox never shows an older frame than FIFO for the same presents", "[display]") {
  const Panel panel(panel_90hz());
  const std::uint64_t seed = GENERATE(1, 2, 3, 4, 5);
  RandomStream rng = RandomStream::for_component(seed, "presents");
  Presenter fifo(panel, {PresentMode::fifo, 3}), mailbox(panel, {PresentMode::mailbox, 3});
  int held_fifo = -1, held_mailbox = -1;  // acquired images, -1: none
  TimePoint t = TimePoint::origin();
  const TimePoint end = panel.vblank_start(300);
  std::int64_t id = 0;
  while (t < end) {
    t += Duration::from_ms(rng.uniform(0.0, 15.0));  // faster than the refresh on average
    if (t >= end) break;
    if (held_fifo < 0) held_fifo = fifo.acquire(t).value_or(-1);
    if (held_mailbox < 0) held_mailbox = mailbox.acquire(t).value_or(-1);
    if (held_fifo < 0 || held_mailbox < 0) continue;  // the same sequence for both: present when both can
    fifo.present(t, held_fifo, id);
    mailbox.present(t, held_mailbox, id);
    ++id;
    held_fifo = held_mailbox = -1;
  }
  fifo.advance_to(end);
  mailbox.advance_to(end);
  REQUIRE(fifo.refreshes().size() == mailbox.refreshes().size());
  int newer = 0;
  for (std::size_t i = 0; i < fifo.refreshes().size(); ++i) {
    const std::int64_t f = fifo.refreshes()[i].bands.front().frame_id;
    const std::int64_t m = mailbox.refreshes()[i].bands.front().frame_id;
    CHECK(m >= f);
    if (m > f) ++newer;
  }
  CHECK(newer > 0);  // the test can tell them apart
  CHECK(presentation_stats(mailbox).frames_dropped > 0);
  CHECK(presentation_stats(fifo).frames_dropped == 0);
}

TEST_CASE("Mailbox shows the newest of several frames presented within a period", "[display]") {
  const Panel panel(panel_100hz());
  Presenter p(panel, {PresentMode::mailbox, 3});
  for (int k = 0; k < 3; ++k) {
    const TimePoint t = TimePoint::origin() + 1_ms + 3_ms * k;
    const int img = *p.acquire(t);
    p.present(t, img, k);
  }
  p.advance_to(panel.vblank_start(1));
  CHECK(p.refreshes()[1].bands.front().frame_id == 2);
  CHECK(p.frames()[0].replaced);
  CHECK(p.frames()[1].replaced);
  CHECK(presentation_stats(p).frames_dropped == 2);
}
