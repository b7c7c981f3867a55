#include "sim/display_config.h"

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
  c.pixel_switch = d.get_ms("pixel_switch_ms", 0.1, Range::closed(0, 100));
  if (c.pixel_switch > period)
    d.fail("pixel_switch_ms",
           "the switching time (" + ms(c.pixel_switch) + ") exceeds the refresh period (" + ms(period) + ")");
  c.persistence = d.get_ms("persistence_ms", 0.0, Range::non_negative());
  if (c.pixel_switch + c.persistence > period)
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

nlohmann::json to_json(const PresentationReport& r) {
  const display::PresentationStats& s = r.stats;
  nlohmann::json j = {{"arrangement", r.arrangement},
                      {"present_mode", r.present_mode},
                      {"refreshes", s.refreshes},
                      {"refreshes_with_frame", s.refreshes_with_frame},
                      {"repeated_refreshes", s.repeated_refreshes},
                      {"torn_refreshes", s.torn_refreshes},
                      {"tear_lines", s.tear_lines},
                      {"frames_presented", s.frames_presented},
                      {"frames_shown", s.frames_shown},
                      {"frames_dropped", s.frames_dropped},
                      {"frames_pending", s.frames_pending},
                      {"judder",
                       {{"display_periods_mean", s.display_periods_mean},
                        {"display_periods_stddev", s.display_periods_stddev},
                        {"display_periods_max", s.display_periods_max},
                        {"cadence_changes", s.cadence_changes}}}};
  if (r.arrangement == "compositor")
    j["compositor"] = {{"warps", r.warps}, {"late_warps", r.late_warps}, {"lost_warps", r.lost_warps}};
  if (r.arrangement == "beam_racing")
    j["beam_racing"] = {{"slices", r.slices},
                        {"late_slices", r.late_slices},
                        {"dropped_slices", r.dropped_slices},
                        {"stale_lines", r.stale_lines}};
  if (r.paced_frames_shown > 0)
    j["pacer"] = {{"frames_shown", r.paced_frames_shown},
                  {"prediction_error_ms_mean", r.prediction_error_ms_mean},
                  {"prediction_error_ms_max_abs", r.prediction_error_ms_max_abs}};
  return j;
}

}  // namespace mtp::sim
