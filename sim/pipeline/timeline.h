// timeline.h: a run's events as a Chrome trace-event JSON timeline (Perfetto, chrome://tracing).
// Models: a "thread" per track (tracker reports, predictor calls, frames or beam-racing slices, compositor
// warps, vblanks, scanout bands, photons) of slices ("X"; a report lasts to its arrival or the next sample)
// and instants ("i"); flow arrows ("s"/"f", drawn mid-slice) from the report behind a pose to the frame or
// warp that used it and on to the first scanout band that showed it. Events starting in the window only,
// streamed, so memory is constant in the run's length; µs printed exactly from the int64 ns.
// Ignores: warps that never reached the screen (lost or replaced). Source: Google's "Trace Event Format".
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "display/panel.h"
#include "sim/pipeline/vwg_loop.h"
#include "tracking/tracker.h"

namespace mtp::sim {

// Events starting in [begin, end) are written.
struct TimelineWindow {
  TimePoint begin = TimePoint::min(), end = TimePoint::max();
  bool contains(TimePoint t) const { return t >= begin && t < end; }
};

// Where a run writes its timeline (run_experiment's optional argument).
struct TimelineTarget {
  std::ostream* out = nullptr;
  TimelineWindow window;
};

// ns as the format's µs: "-12.5", "1000", "3600000000.001" (no exponent, no rounding).
std::string micros_text(std::int64_t ns);

// Writes the trace as the run goes: a RefreshSink receiving the frames and refreshes (and passing them on
// to `next`, the measurement), and a ReportObserver of the tracker's reports (timeline_tracker below).
class TimelineRecorder final : public RefreshSink, public tracking::ReportObserver {
 public:
  TimelineRecorder(const TimelineTarget& target, const display::Panel& panel, const LoopConfig& loop,
                   const std::string& title, RefreshSink& next);
  void frame(const FrameRecord& f) override;
  void refresh(const RefreshRecord& r) override;
  void observe(const tracking::TrackerReport& r) override;
  // Writes what is held back (the last report) and closes the JSON; the stream's state tells success.
  void finish();

 private:
  enum Track : int { reports = 1, predictor, app, warps, vblanks, bands, photons };
  // One event: `rest` holds every field but ts and dur, which are spliced in exactly.
  void put(Track track, const char* phase, TimePoint ts, std::optional<Duration> dur, nlohmann::json rest);
  // An arrow from the slice (from, its start and duration) to the slice (to, ...), written when both
  // slices start in the window.
  struct Slice {
    Track track;
    TimePoint start;
    Duration dur;
  };
  void flow(const Slice& from, const Slice& to, const char* name);
  void write_report(const tracking::TrackerReport& r, Duration dur);
  // The report slice whose sample time is `sensor`, written or held (its arrows then wait for it).
  void flow_from_report(TimePoint sensor, const Slice& to, const char* name);
  void shown_band(const RefreshRecord& rr, const ShownBand& b, TimePoint start, TimePoint end);
  void metadata(Track track, const std::string& name);

  std::ostream& out_;
  TimelineWindow w_;
  const display::Panel& panel_;
  RefreshSink& next_;
  bool first_event_ = true;
  std::uint64_t flows_ = 0;
  std::optional<tracking::TrackerReport> held_;         // the newest report, written once the next is seen
  std::vector<std::pair<Slice, const char*>> waiting_;  // arrows from the held report
  std::deque<Slice> recent_reports_;                    // the last reports written
  std::map<std::int64_t, Slice> unshown_;               // frames in the window not shown yet, by id
  TimePoint last_warp_ = TimePoint::min();              // the newest warp written (its pose read time)
  std::int64_t newest_shown_ = -1;
};

// A tracker that hands every report to the recorder as well: newest(t) is deliver(t) to the recorder
// and the last report, which the Tracker contract makes the same answer.
class TimelineTracker final : public tracking::Tracker {
 public:
  TimelineTracker(tracking::Tracker& inner, TimelineRecorder& rec) : inner_(inner), rec_(rec) {}
  std::optional<tracking::TrackerReport> newest(TimePoint t) override;
  void deliver(TimePoint t, tracking::ReportObserver& to) override;
  std::uint64_t reports() const override { return inner_.reports(); }
  std::string describe() const override { return inner_.describe(); }
  std::vector<std::pair<std::string, std::uint64_t>> counters() const override { return inner_.counters(); }

 private:
  tracking::Tracker& inner_;
  TimelineRecorder& rec_;
  std::optional<tracking::TrackerReport> newest_;
};

}  // namespace mtp::sim
