// beam_racing.h: front-buffer rendering in horizontal slices, each racing the beam to its lines.
//
// Models: the application renders straight into the buffer being scanned out, one refresh at a time, in
// N slices of consecutive scanout lines (slice k: lines [k·L/N, (k+1)·L/N)). Slice k of refresh n is due
// when the beam reads its first line (panel.h line_scan_time); its rendering starts `lead` before that
// (but not before the previous slice is done) and its pixels land in the buffer, all at once, when it
// is done. A slice done at or after its due time is late: the lines the beam read before it was done
// show what the buffer held (the previous refresh's content), the rest the new slice. Each slice is
// rendered for the pose sampled at its start, which is what beam racing buys. Ignores: GPU preemption
// granularity, the cost of switching between slices, and slices torn by writes racing the reads of the
// previous refresh (a lead shorter than a period avoids them). Follows model notes §7.4 (beam racing).
#pragma once

#include <cstdint>
#include <vector>

#include "display/panel.h"
#include "sim/core/time.h"

namespace mtp::display {

struct BeamRacingConfig {
  int slices = 4;                   // horizontal slices per refresh, 1 .. lines
  Duration lead = Duration::ms(2);  // a slice's rendering starts this long before the beam reaches it
};

struct SliceRun {
  int slice = 0;
  int line_begin = 0, line_end = 0;
  TimePoint due;    // scan time of the slice's first line
  TimePoint start;  // rendering starts (the slice's pose is sampled here)
  TimePoint done;   // its pixels are in the buffer
  bool late = false;
  int first_fresh_line = 0;  // first line showing this slice (line_end: none; line_begin: all)
};

int slice_line_begin(int lines, int slices, int k);

// Races refresh n: slice k renders for slice_times[k] (one entry per slice), starting at
// max(due_k - lead, the previous slice's done, not_before). Throws std::invalid_argument on a slice
// count outside [1, lines] or a wrong number of slice times.
std::vector<SliceRun> race_refresh(const Panel& panel, std::int64_t refresh, const BeamRacingConfig& config,
                                   const std::vector<Duration>& slice_times,
                                   TimePoint not_before = TimePoint::min());

int late_slices(const std::vector<SliceRun>& runs);
// Lines of the refresh that show stale (previous-refresh) content because their slice was late.
int stale_lines(const std::vector<SliceRun>& runs);

}  // namespace mtp::display
