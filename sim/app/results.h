// results.h: an experiment's results folder: frames.csv and bands.csv streamed as the run goes, then
// rows.csv and summary.json (listing every file, the folder's mtpsim marker), committed atomically.
//
// Models: the outputs of sim/pipeline/experiment.h in the staging folder of a ResultsDir (results_dir.h),
// written through a buffer of 1 MiB with std::to_chars, so memory stays constant in the run's length and
// nothing appears in the final folder until the commit. Ignores: compression of the CSVs.
#pragma once

#include <filesystem>

#include "sim/app/results_dir.h"
#include "sim/pipeline/experiment.h"

namespace mtp::sim {

// Runs the experiment with its CSVs streamed into `out`'s staging folder (the files enabled in spec).
// With `timeline`, the run's events go there too (sim/pipeline/timeline.h).
// Does not commit: finish_results does, so that a run that measured nothing can be refused first.
ExperimentResult run_into(const ExperimentSpec& spec, ResultsDir& out,
                          const TimelineTarget* timeline = nullptr);
// rows.csv (if enabled) and summary.json, then the commit.
void finish_results(const ExperimentSpec& spec, const ExperimentResult& result, ResultsDir& out);

// For a result that kept its frames and bands (run_experiment(spec)): every file, committed.
void write_results(const ExperimentSpec& spec, const ExperimentResult& result, ResultsDir& out);
void write_results(const ExperimentSpec& spec, const ExperimentResult& result,
                   const std::filesystem::path& dir);

}  // namespace mtp::sim
