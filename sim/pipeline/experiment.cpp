#include "sim/pipeline/experiment.h"

#include "sim/pipeline/measurer.h"

namespace mtp::sim {

namespace {

// Keeps what it is given.
class Keeper final : public ExperimentOutput {
 public:
  explicit Keeper(ExperimentResult& r) : r_(r) {}
  void frame(const DisplayedFrame& d) override { r_.frames.push_back(d); }
  void band(const BandRow& b) override { r_.bands.push_back(b); }

 private:
  ExperimentResult& r_;
};

}  // namespace

ExperimentResult run_experiment(const ExperimentSpec& spec, ExperimentOutput& out,
                                const TimelineTarget* timeline) {
  const display::Panel panel(spec.panel);
  const tracking::MotionSource& truth = *spec.motion.truth;
  const std::unique_ptr<tracking::Tracker> tracker = spec.stages.tracker(truth);
  const std::unique_ptr<tracking::Predictor> predictor = spec.stages.predictor();
  const std::unique_ptr<RenderCost> cost = spec.stages.render_cost(spec.seed);
  const std::unique_ptr<Warp> warp = make_warp(spec.stages.warp, spec.stages.viewpoints);
  LoopConfig loop_config = spec.loop;
  loop_config.seed = spec.seed;
  if (spec.progress) loop_config.progress = [&spec](double done) { spec.progress("simulating", done); };
  ExperimentResult r;
  r.reference_line = panel.lines() / 2;
  Measurer m(spec, panel, out, r);
  LoopSummary loop;
  if (timeline) {
    // The recorder sees every report and refresh on its way to the measurement.
    TimelineRecorder rec(*timeline, panel, loop_config, spec.name, m);
    TimelineTracker recorded(*tracker, rec);
    loop = run_pipeline(panel, loop_config, Stages{recorded, *predictor, *cost, *warp}, rec);
    rec.finish();
  } else {
    loop = run_pipeline(panel, loop_config, Stages{*tracker, *predictor, *cost, *warp}, m);
  }
  m.finish();
  r.events = loop.events;
  r.presentation = loop.presentation;
  r.tracker_reports = tracker->reports();
  r.tracker_counters = tracker->counters();
  return r;
}

ExperimentResult run_experiment(const ExperimentSpec& spec) {
  ExperimentResult r;
  Keeper keep(r);
  ExperimentResult run = run_experiment(spec, keep);
  run.frames = std::move(r.frames);
  run.bands = std::move(r.bands);
  return run;
}

}  // namespace mtp::sim
