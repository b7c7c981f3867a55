// measurer.h: the experiment's measurement, refresh by refresh (sim/pipeline/experiment.h says what).
// Models: the reference line's and the measured lines' points, each refresh's error and latency at
// them against the truth at their photon times, streamed to the output and to constant-memory
// statistics (sim/metrics/streaming_stats_block.h). Ignores: refreshes before the warm-up or showing
// no tracked frame. Internal to sim/pipeline (run_experiment drives it).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "display/panel.h"
#include "sim/metrics/error_batch.h"
#include "sim/metrics/streaming_stats.h"
#include "sim/metrics/streaming_stats_block.h"
#include "sim/pipeline/experiment.h"
#include "sim/pipeline/image_measure.h"
#include "sim/pipeline/vwg_loop.h"

namespace mtp::sim {

// The points measured on one line: (eye, pixel coordinates with y up).
struct LinePoint {
  std::size_t eye;
  glm::dvec2 pixel;
  Vec3 direction;  // the eye's view direction through the pixel
};
struct LinePoints {
  int line = 0;
  std::vector<LinePoint> points;
};

// The measured points of `line`: [metrics] columns across it, in each eye that sees it.
LinePoints points_of(const display::Panel& panel, const MetricSpec& m, int line);

class Measurer final : public RefreshSink {
 public:
  Measurer(const ExperimentSpec& spec, const display::Panel& panel, ExperimentOutput& out,
           ExperimentResult& r);

  // Measures one refresh (those before the warm-up, or showing no tracked frame, are skipped).
  void refresh(const RefreshRecord& rr) override;
  // Every frame as it starts (the image path keeps its render pose).
  void frame(const FrameRecord& f) override;

  // The measured lines: the band and pose each shows, then every point's error in one batch where the
  // model allows it (metrics/error_batch.h: bit for bit error_px), then the statistics in line order.
  // A refresh of one band showing one pose (the common case) is the reference line's band on every
  // line: nothing per line is looked up or copied.
  void measure_lines(const RefreshRecord& rr);

  // The statistics into the result, once the run is over.
  void finish();

  // The image path's measure of one refresh (ImageMeasure) into d and the per-line statistics.
  void measure_image(const RefreshRecord& rr, DisplayedFrame& d);

 private:
  // One round of a per-line block: value(i) for every measured line i where has(i), written as one
  // row where `every` line has one (a refresh showing one pose).
  template <class Has, class Value>
  static void put_lines(StreamingStatsBlock& block, bool every, Has has, Value value);

  // The band showing a line: bands are in line order, so a binary search (a refresh torn at every line
  // has as many bands as lines).
  static const ShownBand& band_of(const RefreshRecord& rr, int line);

  // A line's photon time less its refresh's scanout start depends only on the refresh's timing (its
  // active scanout, the next one's, and the time between their starts), so it is computed once for
  // each timing seen and kept: a fixed-rate panel has a few (a 90 Hz period is 11 111 111 or
  // 11 111 112 ns, in a repeating pattern), a variable one replaces the oldest.
  const std::vector<Duration>& photon_offsets(const display::Panel::RefreshTimes& t);

  const ExperimentSpec& spec_;
  const display::Panel& panel_;
  const tracking::MotionSource& truth_;
  ExperimentOutput& out_;
  ExperimentResult& r_;
  TimePoint measure_from_;
  LinePoints ref_;
  std::vector<LinePoints> lines_;
  // Per measured line, side by side (metrics/streaming_stats_block.h).
  StreamingStatsBlock line_err_{0, pixel_stats()}, line_lat_{0, ms_stats()};
  // Photon offsets per refresh timing, [0] the reference line, [1 + i] measured line i; and this
  // refresh's photon times and truth in that order.
  struct Timing {
    Duration active, next_active, period;
    std::vector<Duration> offsets;
  };
  static constexpr std::size_t kTimingsKept = 8;
  std::vector<Timing> timings_;
  std::size_t next_timing_ = 0;
  std::vector<TimePoint> photon_;
  std::vector<Pose> truth_at_;
  // Per measured line, this refresh: the band showing it (null: not measured) and the pose shown.
  std::vector<const ShownBand*> line_band_;
  std::vector<Pose> line_shown_;
  // Every measured point in line order (line i's are [item_begin_[i], item_begin_[i + 1])).
  bool batched_ = false;
  metrics::ErrorBatch batch_;
  std::vector<std::size_t> item_begin_;
  std::size_t max_points_ = 0;              // the most points on one line
  std::size_t points_per_line_ = SIZE_MAX;  // the fewest points on one line
  // Errors resolved to a thousandth of a pixel and times to a nanosecond (1e-6 ms, the clock's own
  // resolution); smaller magnitudes count as zero, so that rare near-zero values (a drifting fused yaw
  // carries the error through zero now and then) do not spread the histograms over ever more decades
  // in long runs. summary.json states the resolution.
  static StreamingStats pixel_stats();
  static StreamingStats ms_stats();
  // Per displayed frame, in finish()'s order: error (mean and max over the reference line's points),
  // small-angle error, latency and its spans, horizon, the runtime's three spans.
  // The image path ([render] kind other than none): the measure, its lines ([0] the reference line, then
  // the measured lines), their eyes, and its statistics per line and per refresh (ImageFrameErrors' order).
  std::unique_ptr<ImageMeasure> image_;
  std::vector<int> image_lines_;
  std::vector<std::vector<std::size_t>> image_eyes_;
  StreamingStatsBlock image_line_err_{0, pixel_stats()};
  StreamingStatsBlock image_frame_{{pixel_stats(), pixel_stats(), pixel_stats(), pixel_stats(), pixel_stats(),
                                    share_stats(), share_stats()}};
  static StreamingStats share_stats();
  StreamingStatsBlock frame_{{pixel_stats(), pixel_stats(), pixel_stats(), ms_stats(), ms_stats(), ms_stats(),
                              ms_stats(), ms_stats(), ms_stats(), ms_stats(), ms_stats(), ms_stats(),
                              ms_stats()}};
};

}  // namespace mtp::sim
