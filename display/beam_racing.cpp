#include "display/beam_racing.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace mtp::display {

int slice_line_begin(int lines, int slices, int k) {
  return static_cast<int>(std::int64_t{k} * lines / slices);
}

bool refresh_dropped(const Panel& panel, std::int64_t refresh, TimePoint gpu_free) {
  return gpu_free >= panel.scanout_end(refresh);
}

std::vector<SliceRun> race_refresh(const Panel& panel, std::int64_t refresh, const BeamRacingConfig& config,
                                   const std::vector<Duration>& slice_times, TimePoint not_before) {
  const int lines = panel.lines();
  if (config.slices < 1 || config.slices > lines)
    throw std::invalid_argument("mtpsim: beam racing: slices must be in [1, " + std::to_string(lines) + "]");
  if (static_cast<int>(slice_times.size()) != config.slices)
    throw std::invalid_argument("mtpsim: beam racing: one render time per slice is needed");
  std::vector<SliceRun> runs;
  if (refresh_dropped(panel, refresh, not_before)) return runs;
  runs.reserve(slice_times.size());
  TimePoint free_at = not_before;
  for (int k = 0; k < config.slices; ++k) {
    SliceRun r;
    r.slice = k;
    r.line_begin = slice_line_begin(lines, config.slices, k);
    r.line_end = slice_line_begin(lines, config.slices, k + 1);
    // The beam reads first at equal times: a line shows the slice only if it was done before its scan.
    r.due = panel.line_scan_time(refresh, r.line_begin) - Duration::ns(1);
    r.start = std::max(r.due - config.lead, free_at);
    r.done = r.start + slice_times[static_cast<std::size_t>(k)];
    r.late = r.done > r.due;
    r.first_fresh_line =
        std::clamp(panel.first_line_scanned_after(refresh, r.done), r.line_begin, r.line_end);
    free_at = r.done;
    runs.push_back(r);
  }
  return runs;
}

BeamRacer::BeamRacer(const Panel& panel, const BeamRacingConfig& config)
    : panel_(panel), config_(config), buffer_(panel, config.slices) {}

std::vector<SliceRun> BeamRacer::race(const std::vector<Duration>& slice_times) {
  std::vector<SliceRun> runs = race_refresh(panel_, next_, config_, slice_times, gpu_free_);
  for (const SliceRun& r : runs) {
    buffer_.write(r.slice, next_id_++, r.done);
    gpu_free_ = r.done;
  }
  ++next_;
  return runs;
}

std::vector<ScreenBand> BeamRacer::shown(std::int64_t n) {
  if (n < read_from_ || n >= next_)
    throw std::logic_error("mtpsim: beam racing: refresh " + std::to_string(n) +
                           " is not raced yet or was read before an already read one");
  // Forget only what no line of refresh n or later can show: refresh n's scanout may still read the
  // writes of refresh n-1 (and of n+1, raced ahead).
  buffer_.forget_before(panel_.scanout_start(n));
  read_from_ = n;
  return buffer_.scan(n);
}

int late_slices(const std::vector<SliceRun>& runs) {
  return static_cast<int>(std::count_if(runs.begin(), runs.end(), [](const SliceRun& r) { return r.late; }));
}

int stale_lines(const std::vector<SliceRun>& runs) {
  int n = 0;
  for (const SliceRun& r : runs) n += r.first_fresh_line - r.line_begin;
  return n;
}

}  // namespace mtp::display
