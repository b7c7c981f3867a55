#include "sim/pipeline/timeline.h"

#include <algorithm>
#include <cstdlib>

namespace mtp::sim {

namespace {

constexpr std::size_t kRecentReports = 256;  // reports kept to bind arrows from (a frame uses a recent one)

std::int64_t ns(TimePoint t) {
  return t.ns_since_origin();
}

TimePoint mid(TimePoint start, Duration dur) {
  return start + dur / 2;
}

}  // namespace

std::string micros_text(std::int64_t v) {
  // |v| without overflow at INT64_MIN: the quotient and remainder of the negative value, negated.
  const bool negative = v < 0;
  const std::int64_t whole = v / 1000, frac = v % 1000;
  std::string s = negative ? "-" : "";
  s += std::to_string(negative ? -(whole) : whole);
  int f = static_cast<int>(negative ? -frac : frac);
  if (f != 0) {
    char digits[4] = {static_cast<char>('0' + f / 100), static_cast<char>('0' + f / 10 % 10),
                      static_cast<char>('0' + f % 10), 0};
    std::string d = digits;
    while (d.back() == '0') d.pop_back();
    s += "." + d;
  }
  return s;
}

TimelineRecorder::TimelineRecorder(const TimelineTarget& target, const display::Panel& panel,
                                   const LoopConfig& loop, const std::string& title, RefreshSink& next)
    : out_(*target.out), w_(target.window), panel_(panel), next_(next) {
  out_ << "{\"displayTimeUnit\":\"ns\",\"traceEvents\":[\n";
  put(Track::reports, "M", TimePoint::origin(), std::nullopt,
      {{"name", "process_name"}, {"args", {{"name", "mtpsim: " + title}}}});
  metadata(Track::reports, "tracker reports");
  metadata(Track::predictor, "predictor calls");
  metadata(Track::app, loop.beam_racing ? "beam racing slices (render)" : "application frames (render)");
  if (loop.compositor.enabled) metadata(Track::warps, "compositor warps");
  metadata(Track::vblanks, "vblanks");
  metadata(Track::bands, "scanout bands");
  metadata(Track::photons, "photons (reference line)");
}

void TimelineRecorder::metadata(Track track, const std::string& name) {
  put(track, "M", TimePoint::origin(), std::nullopt, {{"name", "thread_name"}, {"args", {{"name", name}}}});
  put(track, "M", TimePoint::origin(), std::nullopt,
      {{"name", "thread_sort_index"}, {"args", {{"sort_index", static_cast<int>(track)}}}});
}

void TimelineRecorder::put(Track track, const char* phase, TimePoint ts, std::optional<Duration> dur,
                           nlohmann::json rest) {
  rest["pid"] = 1;
  rest["tid"] = static_cast<int>(track);
  rest["ph"] = phase;
  const std::string fields = rest.dump();  // "{...}", never empty: pid, tid and ph are in it
  out_ << (first_event_ ? "" : ",\n") << "{";
  first_event_ = false;
  if (dur) out_ << "\"dur\":" << micros_text(dur->count_ns()) << ",";
  if (phase[0] != 'M') out_ << "\"ts\":" << micros_text(ns(ts)) << ",";
  out_.write(fields.data() + 1, static_cast<std::streamsize>(fields.size() - 1));
}

void TimelineRecorder::flow(const Slice& from, const Slice& to, const char* name) {
  if (!w_.contains(from.start) || !w_.contains(to.start)) return;
  const std::uint64_t id = ++flows_;
  put(from.track, "s", mid(from.start, from.dur), std::nullopt,
      {{"name", name}, {"cat", "flow"}, {"id", id}});
  put(to.track, "f", mid(to.start, to.dur), std::nullopt,
      {{"name", name}, {"cat", "flow"}, {"id", id}, {"bp", "e"}});
}

void TimelineRecorder::flow_from_report(TimePoint sensor, const Slice& to, const char* name) {
  if (!w_.contains(sensor)) return;
  if (held_ && held_->sensor_time == sensor) {
    waiting_.emplace_back(to, name);
    return;
  }
  for (auto it = recent_reports_.rbegin(); it != recent_reports_.rend(); ++it)
    if (it->start == sensor) {
      flow(*it, to, name);
      return;
    }
}

void TimelineRecorder::observe(const tracking::TrackerReport& r) {
  if (held_) {
    const Duration until_next = r.sensor_time - held_->sensor_time;
    write_report(*held_,
                 std::max(Duration::zero(), std::min(held_->arrival - held_->sensor_time, until_next)));
  }
  held_ = r;
}

void TimelineRecorder::write_report(const tracking::TrackerReport& r, Duration dur) {
  const Slice s{Track::reports, r.sensor_time, dur};
  if (w_.contains(r.sensor_time)) {
    put(Track::reports, "X", r.sensor_time, dur,
        {{"name", "report " + std::to_string(r.sequence)},
         {"args",
          {{"sequence", r.sequence},
           {"sensor_ns", ns(r.sensor_time)},
           {"arrival_ns", ns(r.arrival)},
           {"has_gyro", r.gyro_rad_s.has_value()}}}});
    recent_reports_.push_back(s);
    if (recent_reports_.size() > kRecentReports) recent_reports_.pop_front();
  }
  for (const auto& [to, name] : waiting_) flow(s, to, name);
  waiting_.clear();
}

void TimelineRecorder::frame(const FrameRecord& f) {
  next_.frame(f);
  if (!w_.contains(f.start)) return;
  const Slice s{Track::app, f.start, f.render_done - f.start};
  const std::string name =
      f.slice >= 0 ? "slice " + std::to_string(f.slice) + " of refresh " + std::to_string(f.target_refresh)
                   : "frame " + std::to_string(f.frame_id);
  put(Track::app, "X", f.start, s.dur,
      {{"name", name},
       {"args",
        {{"frame_id", f.frame_id},
         {"pose_read_ns", ns(f.use.read)},
         {"target_display_ns", ns(f.target_display)},
         {"tracked", f.use.tracked}}}});
  if (w_.contains(f.use.read))
    put(Track::predictor, "i", f.use.read, std::nullopt,
        {{"name", "predict for " + name},
         {"s", "t"},
         {"args",
          {{"target_ns", ns(f.target_display)},
           {"report_sensor_ns", ns(f.use.sensor)},
           {"horizon_ns", f.use.horizon.count_ns()}}}});
  if (f.use.tracked) flow_from_report(f.use.sensor, s, "pose sample -> frame");
  unshown_[f.frame_id] = s;
}

void TimelineRecorder::refresh(const RefreshRecord& rr) {
  next_.refresh(rr);
  const display::Panel::RefreshTimes t = panel_.refresh_times(rr.refresh);
  if (w_.contains(rr.vblank))
    put(Track::vblanks, "X", rr.vblank, t.scanout_start - rr.vblank,
        {{"name", "vblank " + std::to_string(rr.refresh)}, {"args", {{"refresh", rr.refresh}}}});
  const std::int64_t lines = panel_.lines();
  const auto line_start = [&](int line) { return t.scanout_start + t.active * line / lines; };
  std::int64_t oldest = -1;
  for (const ShownBand& b : rr.bands) {
    shown_band(rr, b, line_start(b.line_begin), line_start(b.line_end));
    if (b.frame_id >= 0 && (oldest < 0 || b.frame_id < oldest)) oldest = b.frame_id;
  }
  // Later refreshes show frames at least as new as the oldest this one showed: the older ones were dropped.
  if (oldest >= 0) unshown_.erase(unshown_.begin(), unshown_.lower_bound(oldest));
  const int ref = panel_.lines() / 2;
  const auto it = std::upper_bound(rr.bands.begin(), rr.bands.end(), ref,
                                   [](int l, const ShownBand& b) { return l < b.line_end; });
  const TimePoint photon = panel_.photon_time(t, ref);
  if (it != rr.bands.end() && it->frame_id >= 0 && w_.contains(photon))
    put(Track::photons, "i", photon, std::nullopt,
        {{"name", "photon of frame " + std::to_string(it->frame_id)},
         {"s", "t"},
         {"args", {{"refresh", rr.refresh}, {"frame_id", it->frame_id}, {"line", ref}}}});
}

void TimelineRecorder::shown_band(const RefreshRecord& rr, const ShownBand& b, TimePoint start,
                                  TimePoint end) {
  const Slice band{Track::bands, start, end - start};
  if (w_.contains(start))
    put(Track::bands, "X", start, band.dur,
        {{"name", b.frame_id >= 0 ? "frame " + std::to_string(b.frame_id) : std::string("black")},
         {"args",
          {{"refresh", rr.refresh},
           {"line_begin", b.line_begin},
           {"line_end", b.line_end},
           {"frame_id", b.frame_id},
           {"warped", b.warped},
           {"stale", b.stale}}}});
  if (b.frame_id < 0) return;
  const auto frame = unshown_.find(b.frame_id);
  if (b.warped) {
    const PoseUse& u = b.shown.use;
    if (u.read <= last_warp_) return;  // a warp shown before (a repeated refresh, or a lower band)
    last_warp_ = u.read;
    const Slice warp{Track::warps, u.read, u.done - u.read};
    if (w_.contains(u.read)) {
      put(Track::warps, "X", u.read, warp.dur,
          {{"name", "warp of frame " + std::to_string(b.frame_id)},
           {"args", {{"frame_id", b.frame_id}, {"refresh", rr.refresh}}}});
      put(Track::predictor, "i", u.read, std::nullopt,
          {{"name", "predict for the warp of frame " + std::to_string(b.frame_id)},
           {"s", "t"},
           {"args", {{"report_sensor_ns", ns(u.sensor)}, {"horizon_ns", u.horizon.count_ns()}}}});
    }
    if (u.tracked) flow_from_report(u.sensor, warp, "pose sample -> warp");
    if (frame != unshown_.end()) {
      flow(frame->second, warp, "frame -> warp");
      unshown_.erase(frame);
    }
    flow(warp, band, "warp -> scanout");
    return;
  }
  if (frame != unshown_.end()) {
    flow(frame->second, band, "frame -> scanout");
    unshown_.erase(frame);
  }
}

void TimelineRecorder::finish() {
  if (held_) write_report(*held_, held_->arrival - held_->sensor_time);
  held_.reset();
  out_ << "\n]}\n";
  out_.flush();
}

std::optional<tracking::TrackerReport> TimelineTracker::newest(TimePoint t) {
  deliver(t, rec_);
  return newest_;
}

void TimelineTracker::deliver(TimePoint t, tracking::ReportObserver& to) {
  // Every report to `to` and to the recorder (once, when `to` is the recorder itself).
  struct Both final : tracking::ReportObserver {
    tracking::ReportObserver& a;
    TimelineRecorder& b;
    std::optional<tracking::TrackerReport>& last;
    Both(tracking::ReportObserver& x, TimelineRecorder& y, std::optional<tracking::TrackerReport>& l)
        : a(x), b(y), last(l) {}
    void observe(const tracking::TrackerReport& r) override {
      if (&a != &b) a.observe(r);
      b.observe(r);
      last = r;
    }
  } both(to, rec_, newest_);
  inner_.deliver(t, both);
}

}  // namespace mtp::sim
