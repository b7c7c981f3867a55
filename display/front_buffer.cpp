#include "display/front_buffer.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "display/beam_racing.h"

namespace mtp::display {

FrontBuffer::FrontBuffer(const Panel& panel, int slices) : panel_(panel) {
  if (slices < 1 || slices > panel.lines())
    throw std::invalid_argument("mtpsim: front buffer: slices must be in [1, " +
                                std::to_string(panel.lines()) + "], got " + std::to_string(slices));
  writes_.resize(static_cast<std::size_t>(slices));
}

void FrontBuffer::write(int slice, std::int64_t frame_id, TimePoint done) {
  if (slice < 0 || slice >= slices()) throw std::logic_error("mtpsim: front buffer: no such slice");
  std::deque<Write>& w = writes_[static_cast<std::size_t>(slice)];
  if (!w.empty() && done < w.back().done)
    throw std::logic_error("mtpsim: front buffer: a slice's writes must be done in order");
  w.push_back({frame_id, done});
}

std::vector<ScreenBand> FrontBuffer::scan(std::int64_t refresh) const {
  std::vector<ScreenBand> bands;
  const int lines = panel_.lines();
  for (int k = 0; k < slices(); ++k) {
    const int begin = slice_line_begin(lines, slices(), k), end = slice_line_begin(lines, slices(), k + 1);
    // Write j is shown from the first line read after it is done until the first line read after write
    // j+1 is done; before the first write, nothing.
    int from = begin;
    std::int64_t frame = -1;
    for (const Write& w : writes_[static_cast<std::size_t>(k)]) {
      const int next = std::clamp(panel_.first_line_scanned_after(refresh, w.done), begin, end);
      if (next > from) bands.push_back({from, next, frame});
      from = std::max(from, next);
      frame = w.frame_id;
      if (from == end) break;
    }
    if (from < end) bands.push_back({from, end, frame});
  }
  return bands;
}

void FrontBuffer::forget_before(TimePoint t) {
  for (std::deque<Write>& w : writes_) {
    while (w.size() >= 2 && w[1].done < t) w.pop_front();
  }
}

}  // namespace mtp::display
