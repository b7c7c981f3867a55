// sweep_folder.h: a sweep's results folder, resumable, and never at the cost of a user's files.
// Models: DIR/sweep.json (the marker: program, config, config hash), DIR/points/<run>/ (each run's
// results folder, committed whole by `mtpsim run`'s ResultsDir), DIR/sweep.csv and DIR/sweep.sqlite
// (staged as .NAME.partial-PID, renamed into place), under the lock ".NAME.lock" beside DIR. The same
// sweep again (the same hash) finds its finished points; another sweep's folder, or one holding anything
// mtpsim did not write, is refused naming what is there.
// Ignores: points of other shards of the same sweep in the folder (kept, not gathered).
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "sim/app/results_dir.h"
#include "sim/app/sweep_db.h"

namespace mtp::sim {

class SweepFolder {
 public:
  // Throws OutputError when `dir` may not hold this sweep: `run_ids` are every run of the sweep (all
  // shards); `inputs` the runs' input files, which may not lie inside it.
  SweepFolder(std::filesystem::path dir, const SweepIdentity& id, const std::vector<std::string>& run_ids,
              const std::vector<std::filesystem::path>& inputs);
  const std::filesystem::path& dir() const { return shown_; }
  std::filesystem::path point_dir(const std::string& run) const { return shown_ / "points" / run; }
  // The run's results are there, committed.
  bool finished(const std::string& run) const;
  // Writes `content` to DIR/name (sweep.csv) through a staged file renamed into place.
  void write_file(const std::string& name, const std::string& content) const;
  // A fresh path DIR/.name.partial-PID to build DIR/name in (sweep.sqlite), then commit_file(name).
  std::filesystem::path staged(const std::string& name) const;
  void commit_file(const std::string& name) const;

 private:
  std::filesystem::path shown_;
  std::unique_ptr<FolderLock> lock_;
};

// The names a sweep folder holds beside points/.
inline const std::vector<std::string>& sweep_folder_files() {
  static const std::vector<std::string> names = {"sweep.json", "points", "sweep.csv", "sweep.sqlite"};
  return names;
}

}  // namespace mtp::sim
