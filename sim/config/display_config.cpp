#include "sim/config/display_config.h"

#include <stdexcept>
#include <string>

namespace mtp::sim {

namespace {
using config::Range;

std::string ms(Duration d) {
  return to_string(d);
}

// [compositor] wake = "fraction": the share of the time to the vblank slept, and the wake-up delay.
void read_fraction_wake(const config::Table& c, Duration period, display::CompositorConfig& out) {
  const display::CompositorConfig def;
  const auto when = c.applies_when("wake = \"fraction\"");
  out.wake_fraction = c.get_double("wake_fraction", def.wake_fraction, Range{0.0, 1.0, true, true},
                                   "the share of the time from the swap to the next vblank slept");
  out.wake_delay = c.get_ms("wake_delay_ms", def.wake_delay.millis(),
                            Range::half_open(0.0, period.millis()).described_as("in [0, period)"),
                            "the mean delay after the planned wake (the sleep's overshoot)");
  out.wake_jitter = c.get_ms("wake_jitter_ms", def.wake_jitter.millis(),
                             Range::half_open(0.0, period.millis()).described_as("in [0, period)"),
                             "σ of that delay (a normal; the compositor never wakes before the swap)");
}
}  // namespace

display::PanelConfig read_panel_config(const config::Table& d) {
  const display::PanelConfig def;
  display::PanelConfig c;
  c.refresh_hz = d.get_double("refresh_hz", def.refresh_hz, Range::closed(1.0, 10000.0),
                              "refresh rate, Hz (exact to 1 µHz)");
  const Duration period = display::shortest_period(c.refresh_hz);
  c.vblank =
      d.get_ms("vblank_ms", def.vblank.millis(), Range::non_negative().described_as(">= 0, < the period"),
               "vertical blanking at the start of each refresh");
  if (c.vblank >= period)
    d.fail("vblank_ms", "the vblank (" + ms(c.vblank) + ") must be shorter than the refresh period (" +
                            ms(period) + " at " + std::to_string(c.refresh_hz) + " Hz)");
  c.active = d.get_ms("active_ms", def.active.millis(), Range::non_negative(),
                      "active scanout time; 0: the rest of the period after the vblank; vblank_ms + "
                      "active_ms must not exceed the period");
  if (c.vblank + c.active > period)
    d.fail("active_ms", "vblank_ms + active_ms (" + ms(c.vblank + c.active) +
                            ") exceed the refresh period (" + ms(period) + ")");
  c.rows = static_cast<int>(d.get_int("rows", def.rows, Range::closed(1, 100000), "pixel rows"));
  c.columns = static_cast<int>(d.get_int("columns", def.columns, Range::closed(1, 100000),
                                         "pixel columns (left_to_right: both eyes together)"));
  c.order =
      d.get_enum("scanout", def.order, display::kScanoutOrderNames,
                 "scanout order: rolling is top_to_bottom; global switches every pixel at once when the "
                 "last line is loaded; left_to_right is a landscape panel shared by both eyes, scanned by "
                 "columns, left eye first (its lines are its columns)");
  if (c.order == display::ScanoutOrder::left_to_right && c.columns < 2)
    d.fail("columns", "a left_to_right panel shared by both eyes needs at least 2 columns");
  c.pixel_switch = d.get_ms("pixel_switch_ms", def.pixel_switch.millis(), Range::closed(0, 1000),
                            "pixel switching time (OLED < 0.1, LCD several ms); on a hold-type panel it may "
                            "exceed the period (the light of a line then blends consecutive images)");
  c.persistence = d.get_ms("persistence_ms", def.persistence.millis(), Range::non_negative(),
                           "illumination window per refresh; 0: full-period hold; with a window, "
                           "pixel_switch_ms + persistence_ms must not exceed the period");
  // Switching slower than a refresh is valid only on a hold-type panel (its light blends the images).
  if (c.persistence > Duration::zero() && c.pixel_switch + c.persistence > period)
    d.fail("persistence_ms", "pixel_switch_ms + persistence_ms (" + ms(c.pixel_switch + c.persistence) +
                                 ") exceed the refresh period (" + ms(period) + ")");
  try {
    display::validate(c);
  } catch (const std::invalid_argument& e) {
    d.fail("", e.what());  // every case is caught above; this keeps the two in step
  }
  return c;
}

void read_presentation_config(const config::Table& root, const display::PanelConfig& panel,
                              LoopConfig& loop) {
  const LoopConfig def;
  const Duration period = display::shortest_period(panel.refresh_hz);
  const double period_ms = period.millis();
  const int lines = panel.order == display::ScanoutOrder::left_to_right ? panel.columns : panel.rows;
  const Range within_period = Range{0.0, period_ms, true, true}.described_as("in (0, period)");
  const Range below_period = Range::half_open(0.0, period_ms).described_as("in [0, period)");

  if (const auto p = root.optional_table("present")) {
    loop.present_mode =
        p->get_enum("mode", def.present_mode, display::kPresentModeNames,
                    "how frames reach the panel: fifo (vsync, queue), mailbox (vsync, the newest "
                    "replaces the queued), immediate (vsync off: swaps tear)");
  }
  if (const auto c = root.optional_table("compositor")) {
    loop.compositor.enabled = c->get_bool("enabled", def.compositor.enabled,
                                          "a compositor warps the newest frame late before every vblank");
    loop.compositor.wake = c->get_enum(
        "wake", def.compositor.wake, display::kCompositorWakeNames,
        "when the warp starts: margin, margin_ms before each vblank; fraction, after each swap (the vblank "
        "its previous output was latched at) a sleep of wake_fraction of the time to the next vblank, "
        "then a drawn delay (display/compositor_timing.h)");
    if (loop.compositor.wake == display::CompositorWake::margin) {
      const auto when = c->applies_when("wake = \"margin\"");
      loop.compositor.margin = c->get_ms("margin_ms", def.compositor.margin.millis(), within_period,
                                         "the warp starts this long before each vblank");
    } else {
      read_fraction_wake(*c, period, loop.compositor);
    }
    loop.compositor.warp_time =
        c->get_ms("warp_ms", def.compositor.warp_time.millis(), below_period, "the warp's duration");
  }
  if (const auto p = root.optional_table("pacer")) {
    loop.pacer.enabled = p->get_bool("enabled", def.pacer.enabled,
                                     "an xrWaitFrame-like pacer starts the application's frames");
    loop.pacer.history =
        static_cast<int>(p->get_int("history_frames", def.pacer.history, Range::closed(1, 10000),
                                    "frames the render and compositor time estimates (their maximum) span"));
    loop.pacer.safety =
        p->get_ms("safety_ms", def.pacer.safety.millis(), below_period, "slack kept before the deadline");
  }
  if (const auto b = root.optional_table("beam_racing")) {
    loop.beam_racing = b->get_bool("enabled", def.beam_racing,
                                   "front-buffer rendering in slices just ahead of the beam (not with "
                                   "[compositor])");
    loop.beam.slices = static_cast<int>(b->get_int("slices", def.beam.slices,
                                                   Range::closed(1, lines).described_as("in [1, lines]"),
                                                   "horizontal slices per refresh; each renders for [app] "
                                                   "render_time_ms / slices"));
    loop.beam.lead =
        b->get_ms("lead_ms", def.beam.lead.millis(), within_period,
                  "a slice starts this long before it is due (1 ns before the beam reads its first "
                  "line); a refresh whose scanout ends while the GPU is still busy is dropped; a lead "
                  "longer than the vblank can land a slice while the previous refresh still reads its "
                  "last lines, which then show it (a tear)");
    if (loop.beam_racing && loop.compositor.enabled)
      b->fail("enabled",
              "beam racing renders into the front buffer and cannot be combined with [compositor]");
  }
}

}  // namespace mtp::sim
