// display_config.h: the experiment's display and presentation tables, read into display/ and loop configs.
//
// Keys (units in their names; every key is optional; defaults in the third column):
// [display]  the panel (display::PanelConfig)
//   refresh_hz       number  90       refresh rate, Hz, in [1, 10000] (exact to 1 µHz)
//   vblank_ms        number  1.0      vertical blanking at the start of each refresh, ms, >= 0, < the period
//   active_ms        number  0        active scanout time, ms, >= 0; 0: the rest of the period after the
//                                     vblank; vblank_ms + active_ms must not exceed the period
//   rows             integer 1200     pixel rows, in [1, 100000]
//   columns          integer 1080     pixel columns, in [1, 100000] (left_to_right: both eyes together)
//   scanout          string  "rolling"  rolling (= top_to_bottom) | top_to_bottom | bottom_to_top | global |
//                                     left_to_right (a landscape panel shared by both eyes, scanned by
//                                     columns, left eye first; its lines are its columns)
//   pixel_switch_ms  number  0.1      pixel switching time, ms, in [0, 100] (OLED < 0.1, LCD several ms)
//   persistence_ms   number  0        illumination window per refresh, ms, >= 0; 0: full-period hold;
//                                     pixel_switch_ms + persistence_ms must not exceed the period
// [present]  how frames reach the panel (the swapchain's image count is [app] image_count)
//   mode             string  "fifo"   fifo (vsync, queue) | mailbox (vsync, newest replaces queued) |
//                                     immediate (vsync off: swaps tear)
// [compositor]  a late orientation warp before every vblank
//   enabled          bool    false
//   margin_ms        number  2.0      the warp starts this long before each vblank, ms, in (0, period)
//   warp_ms          number  1.0      the warp's duration, ms, in [0, period)
// [pacer]  an xrWaitFrame-like pacer for the application's frames
//   enabled          bool    false
//   history_frames   integer 8        frames the render/compositor time estimates (their maximum) span, >= 1
//   safety_ms        number  0.5      slack kept before the deadline, ms, in [0, period)
// [beam_racing]  front-buffer rendering in slices just ahead of the beam (not with a compositor)
//   enabled          bool    false
//   slices           integer 4        horizontal slices per refresh, in [1, lines]; each renders for
//                                     [app] render_time_ms / slices
//   lead_ms          number  2.0      a slice starts this long before it is due (1 ns before the beam reads
//                                     its first line), ms, in (0, period); a refresh whose scanout ends
//                                     while the GPU is still busy is dropped
#pragma once

#include <nlohmann/json.hpp>

#include "display/panel.h"
#include "sim/config/config.h"
#include "sim/pipeline/vwg_loop.h"

namespace mtp::sim {

// [display] into a panel config; range errors name the key (a vblank as long as the period included).
display::PanelConfig read_panel_config(const config::Table& display);

// [present], [compositor], [pacer] and [beam_racing] (each optional) of the document root into `loop`,
// checked against the panel (margins shorter than its period, slices no more than its lines).
void read_presentation_config(const config::Table& root, const display::PanelConfig& panel, LoopConfig& loop);

// The presentation report for summary.json.

}  // namespace mtp::sim
