#include "sim/config/display_config.h"

#include <stdexcept>
#include <string>

namespace mtp::sim {

namespace {
using config::Range;

std::string ms(Duration d) {
  return to_string(d);
}
}  // namespace

display::PanelConfig read_panel_config(const config::Table& d) {
  display::PanelConfig c;
  c.refresh_hz = d.get_double("refresh_hz", 90.0, Range::closed(1.0, 10000.0));
  const Duration period = display::shortest_period(c.refresh_hz);
  c.vblank = d.get_ms("vblank_ms", 1.0, Range::non_negative());
  if (c.vblank >= period)
    d.fail("vblank_ms", "the vblank (" + ms(c.vblank) + ") must be shorter than the refresh period (" +
                            ms(period) + " at " + std::to_string(c.refresh_hz) + " Hz)");
  c.active = d.get_ms("active_ms", 0.0, Range::non_negative());
  if (c.vblank + c.active > period)
    d.fail("active_ms", "vblank_ms + active_ms (" + ms(c.vblank + c.active) +
                            ") exceed the refresh period (" + ms(period) + ")");
  c.rows = static_cast<int>(d.get_int("rows", 1200, Range::closed(1, 100000)));
  c.columns = static_cast<int>(d.get_int("columns", 1080, Range::closed(1, 100000)));
  const std::string scan = d.get_choice(
      "scanout", "rolling", {"rolling", "top_to_bottom", "bottom_to_top", "global", "left_to_right"});
  if (scan == "global")
    c.order = display::ScanoutOrder::global;
  else if (scan == "bottom_to_top")
    c.order = display::ScanoutOrder::bottom_to_top;
  else if (scan == "left_to_right")
    c.order = display::ScanoutOrder::left_to_right;
  else
    c.order = display::ScanoutOrder::top_to_bottom;
  if (c.order == display::ScanoutOrder::left_to_right && c.columns < 2)
    d.fail("columns", "a left_to_right panel shared by both eyes needs at least 2 columns");
  c.pixel_switch = d.get_ms("pixel_switch_ms", 0.1, Range::closed(0, 1000));
  c.persistence = d.get_ms("persistence_ms", 0.0, Range::non_negative());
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
  const Duration period = display::shortest_period(panel.refresh_hz);
  const double period_ms = period.millis();
  const int lines = panel.order == display::ScanoutOrder::left_to_right ? panel.columns : panel.rows;

  if (const auto p = root.optional_table("present")) {
    const std::string mode = p->get_choice("mode", "fifo", {"fifo", "mailbox", "immediate"});
    loop.present_mode = mode == "mailbox"     ? display::PresentMode::mailbox
                        : mode == "immediate" ? display::PresentMode::immediate
                                              : display::PresentMode::fifo;
  }
  if (const auto c = root.optional_table("compositor")) {
    loop.compositor.enabled = c->get_bool("enabled", false);
    loop.compositor.margin = c->get_ms("margin_ms", 2.0, Range{0.0, period_ms, true, true});
    loop.compositor.warp_time = c->get_ms("warp_ms", 1.0, Range::half_open(0.0, period_ms));
  }
  if (const auto p = root.optional_table("pacer")) {
    loop.pacer.enabled = p->get_bool("enabled", false);
    loop.pacer.history = static_cast<int>(p->get_int("history_frames", 8, Range::closed(1, 10000)));
    loop.pacer.safety = p->get_ms("safety_ms", 0.5, Range::half_open(0.0, period_ms));
  }
  if (const auto b = root.optional_table("beam_racing")) {
    loop.beam_racing = b->get_bool("enabled", false);
    loop.beam.slices = static_cast<int>(b->get_int("slices", 4, Range::closed(1, lines)));
    loop.beam.lead = b->get_ms("lead_ms", 2.0, Range{0.0, period_ms, true, true});
    if (loop.beam_racing && loop.compositor.enabled)
      b->fail("enabled",
              "beam racing renders into the front buffer and cannot be combined with [compositor]");
  }
}

}  // namespace mtp::sim
