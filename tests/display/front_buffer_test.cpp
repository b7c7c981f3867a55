// The front buffer of beam racing against closed forms: each line shows the newest write to its slice done
// strictly before the beam read it, writes landing mid-scan split a slice at the first line read after
// them, and forgetting old writes never changes what a later refresh shows.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "display/display_test_support.h"
#include "display/front_buffer.h"
#include "sim/core/random.h"

using namespace mtp;
using namespace mtp::display;

using mtp::display::test_support::panel_100hz;

namespace {

TimePoint read_at(std::int64_t n, int line) {
  return TimePoint::origin() + Duration::ns(n * 10'000'000 + 2'000'000 + line * 10'000 + 5'000);
}

// The frame line `line` shows, from the bands.
std::int64_t frame_on(const std::vector<ScreenBand>& bands, int line) {
  for (const ScreenBand& b : bands)
    if (b.line_begin <= line && line < b.line_end) return b.frame_id;
  FAIL("no band covers line " << line);
  return -2;
}

void check_cover(const std::vector<ScreenBand>& bands, int lines) {
  REQUIRE_FALSE(bands.empty());
  CHECK(bands.front().line_begin == 0);
  CHECK(bands.back().line_end == lines);
  for (std::size_t i = 1; i < bands.size(); ++i) CHECK(bands[i].line_begin == bands[i - 1].line_end);
  for (const ScreenBand& b : bands) CHECK(b.line_begin < b.line_end);
}

}  // namespace

TEST_CASE("A slice written exactly when the beam reads a line misses that line", "[display]") {
  const Panel panel(panel_100hz());
  FrontBuffer buf(panel, 4);  // slices of 200 lines
  const int line = GENERATE(200, 201, 333, 399);
  const Duration early = GENERATE(Duration::zero(), 1_ns);
  buf.write(1, 7, read_at(5, line) - early);
  const std::vector<ScreenBand> bands = buf.scan(5);
  check_cover(bands, 800);
  // The lines of slice 1 read before the write show nothing yet; from the first line read after it, 7.
  const int first = early > Duration::zero() ? line : line + 1;
  for (int l = 200; l < 400; ++l) CHECK(frame_on(bands, l) == (l < first ? -1 : 7));
  CHECK(frame_on(bands, 0) == -1);  // other slices were never written
  CHECK(frame_on(bands, 799) == -1);
}

TEST_CASE("Writes landing while the beam reads a slice split it at the first line read after each",
          "[display]") {
  const Panel panel(panel_100hz());
  FrontBuffer buf(panel, 2);  // slices of 400 lines
  buf.write(0, 1, read_at(0, 0) - 1_ms);
  buf.write(0, 2, read_at(1, 0) - 1_ms);    // before refresh 1 reads slice 0: all of it
  buf.write(0, 3, read_at(1, 100));         // line 100 reads 2 first
  buf.write(0, 4, read_at(1, 250) + 1_ns);  // line 250 reads 3, line 251 reads 4
  buf.write(1, 9, read_at(1, 799) + 1_ns);  // after the whole scan: slice 1 still shows nothing
  const std::vector<ScreenBand> bands = buf.scan(1);
  check_cover(bands, 800);
  REQUIRE(bands.size() == 4);
  CHECK(bands[0].line_end == 101);
  CHECK(bands[0].frame_id == 2);
  CHECK(bands[1].line_end == 251);
  CHECK(bands[1].frame_id == 3);
  CHECK(bands[2].line_end == 400);
  CHECK(bands[2].frame_id == 4);
  CHECK(bands[3].frame_id == -1);
  // Refresh 2 reads every write: the newest of each slice.
  const std::vector<ScreenBand> next = buf.scan(2);
  REQUIRE(next.size() == 2);
  CHECK(next[0].frame_id == 4);
  CHECK(next[1].frame_id == 9);
}

TEST_CASE("Forgetting the writes no later line can show leaves every later refresh as it was", "[display]") {
  const Panel panel(panel_100hz());
  const std::uint64_t seed = GENERATE(1, 2, 3);
  RandomStream rng = RandomStream::for_component(seed, "writes");
  FrontBuffer kept(panel, 8), pruned(panel, 8);
  std::vector<TimePoint> last(8, TimePoint::origin());
  std::int64_t id = 0;
  for (std::int64_t n = 0; n < 40; ++n) {
    // Writes of random slices at random times through refresh n (some several per slice).
    for (int i = 0; i < 12; ++i) {
      const int slice = std::min(7, static_cast<int>(rng.uniform(0.0, 8.0)));
      const TimePoint t = std::max(last[static_cast<std::size_t>(slice)],
                                   read_at(n, 0) + Duration::from_ms(rng.uniform(-2.0, 9.0)));
      last[static_cast<std::size_t>(slice)] = t;
      kept.write(slice, id, t);
      pruned.write(slice, id, t);
      ++id;
    }
    const std::vector<ScreenBand> a = kept.scan(n), b = pruned.scan(n);
    check_cover(a, 800);
    REQUIRE(a.size() == b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      CHECK(a[i].line_begin == b[i].line_begin);
      CHECK(a[i].frame_id == b[i].frame_id);
    }
    pruned.forget_before(panel.scanout_start(n + 1));
  }
}

TEST_CASE("A slice's writes out of order and slice counts out of range are refused", "[display]") {
  const Panel panel(panel_100hz());
  CHECK_THROWS_AS(FrontBuffer(panel, 0), std::invalid_argument);
  CHECK_THROWS_AS(FrontBuffer(panel, 801), std::invalid_argument);
  FrontBuffer buf(panel, 4);
  buf.write(2, 0, TimePoint::origin() + 5_ms);
  CHECK_THROWS_AS(buf.write(2, 1, TimePoint::origin() + 4_ms), std::logic_error);
  CHECK_THROWS_AS(buf.write(4, 1, TimePoint::origin() + 6_ms), std::logic_error);
  buf.write(1, 1, TimePoint::origin() + 4_ms);  // another slice: its own order
}
