// timeline_file.h: `mtpsim run --timeline FILE.json [--timeline-window START,END]`: where the timeline goes.
// Models: a new file that appears whole or not at all: checked like every output (output_paths.h: not
// there yet, not an input, its folder writable; nor inside the run's results folder, which a commit
// replaces), written to ".NAME.partial-PID" beside it and linked into place (link(2) refuses an existing
// name) once the run's results are committed; the destructor removes the partial file.
// Ignores: what is in it (sim/pipeline/timeline.h).
#pragma once

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "sim/pipeline/timeline.h"

namespace mtp::sim {

// "START,END" in simulated seconds (decimal, 0 <= START < END), as ns; nullopt with `error` set otherwise.
std::optional<TimelineWindow> parse_timeline_window(const std::string& text, std::string& error);

class TimelineFile {
 public:
  // Throws OutputError (output_paths.h) when `file` may not be written: it exists, is an input, lies in
  // `results_dir`, or its folder is missing or not writable.
  TimelineFile(std::filesystem::path file, const std::vector<std::filesystem::path>& inputs,
               const std::filesystem::path& results_dir);
  ~TimelineFile();
  TimelineFile(const TimelineFile&) = delete;
  TimelineFile& operator=(const TimelineFile&) = delete;
  std::ostream& stream() { return out_; }
  // Closes the file and links it into place; throws std::runtime_error naming the file on failure (a
  // full disk, or a file that appeared at the name meanwhile).
  void publish();
  const std::filesystem::path& path() const { return file_; }

 private:
  std::filesystem::path file_, partial_;
  std::ofstream out_;
  bool published_ = false;
};

}  // namespace mtp::sim
