// experiment_csv.h: an experiment's CSV files: frames.csv, bands.csv and rows.csv.
// Models: the rows as experiment.h measures them; numbers written shortest round-trip (std::to_chars),
// so a reader gets each double back exactly; rows.csv's statistics are printf'd.
// Ignores: the summary (experiment_summary.h).
#pragma once

#include <string>

#include "sim/pipeline/experiment.h"

namespace mtp::sim {

// CSV layouts: the header, and one row (appended to `out`, with std::to_chars).
extern const char* const kFramesCsvHeader;
extern const char* const kBandsCsvHeader;
// frames.csv's header: kFramesCsvHeader, with the image path's columns (ImageFrameErrors) when `image`.
std::string frames_csv_header(bool image);
void append_csv(std::string& out, const DisplayedFrame& d);
void append_csv(std::string& out, const BandRow& b);
std::string frames_csv(const ExperimentResult& result);
std::string rows_csv(const ExperimentResult& result);
std::string bands_csv(const ExperimentResult& result);

}  // namespace mtp::sim
