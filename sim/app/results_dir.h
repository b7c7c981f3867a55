// results_dir.h: a results folder that appears whole or not at all, and never at the cost of a user's files.
// Models: a run's files written to a staging folder beside the final one and renamed into place in one
// rename(2) by commit(), under a lock on the final path; a crash, an exception or a bad config before
// commit() leaves nothing at the final path. Checks: output_paths.h.
// Ignores: fsync durability; network file systems without flock(2).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace mtp::sim {

class ResultsDir {
 public:
  // Throws OutputError (sim/app/output_paths.h) when `final_dir` may not receive results, is not
  // writable, or another run holds its lock; `inputs` are the run's input files (config, traces), which may
  // not lie inside it.
  // Before any work: checks the final path (output_paths.h), takes its lock (flock(2) on ".NAME.lock"
  // beside it, for the object's life; the kernel frees a killed run's; a second run is refused, naming the
  // first), removes killed runs' staging folders and makes this run's (".NAME.partial-PID", marked by
  // ".mtpsim-staging"), proving the location writable. The destructor removes the staging folder, then
  // the lock.
  explicit ResultsDir(std::filesystem::path final_dir, const std::vector<std::filesystem::path>& inputs = {});
  ~ResultsDir();
  ResultsDir(const ResultsDir&) = delete;
  ResultsDir& operator=(const ResultsDir&) = delete;

  // The path to write `name` (a plain file name) to, inside the staging folder; recorded as written.
  std::filesystem::path staged(const std::string& name);
  // Writes `content` to staged(name); throws std::runtime_error naming the final file on failure.
  void write(const std::string& name, const std::string& content);
  // The names written so far, in order (summary.json lists them as the folder's marker).
  const std::vector<std::string>& written() const { return written_; }
  // Checks the final path again, moves earlier mtpsim results aside (".NAME.old-PID"), renames the staging
  // folder into place in one rename(2), then deletes only the files the earlier results listed.
  // Throws Interrupted (sim/app/interrupt.h) instead when SIGINT or SIGTERM came during the run.
  void commit();
  // The final folder, as the user named it.
  const std::filesystem::path& final_dir() const { return shown_; }

 private:
  // The lock file's descriptor, flock(2)ed; the destructor deletes the file and closes it.
  struct Lock {
    int fd = -1;
    std::filesystem::path path;
    Lock() = default;
    Lock(const Lock&) = delete;
    Lock& operator=(const Lock&) = delete;
    ~Lock();
  };
  Lock lock_;  // first, so that it is released last
  std::filesystem::path shown_, final_, staging_;
  std::vector<std::filesystem::path> inputs_;
  std::vector<std::string> written_;
  bool committed_ = false;
};

// The lock of a folder's writer without a ResultsDir (a sweep's folder): ".NAME.lock" beside `dir`,
// flock(2)ed for the object's life, naming this process and `staging` in it; throws OutputError naming
// the holder when another process has it, as ResultsDir's.
class FolderLock {
 public:
  FolderLock(const std::filesystem::path& dir, const std::string& shown, const std::string& staging);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
  std::filesystem::path path_;
};

// The staging folder name of a run with process id `pid` for the final folder name `name`.
std::string staging_name(const std::string& name, long pid);
// The lock file beside the final folder `name` (".NAME.lock").
std::string lock_name(const std::string& name);

}  // namespace mtp::sim
