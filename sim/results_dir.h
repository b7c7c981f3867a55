// results_dir.h: a results directory that appears whole or not at all.
//
// Models: all files of a run are written into a hidden sibling staging directory
// (".NAME.partial-PID"); commit() renames it onto the final path in one rename(2) (an existing results
// directory of the same name is moved aside first and removed after). A crash, an exception or a bad
// config before commit() leaves no file at the final path; the destructor removes the staging
// directory. Ignores: fsync durability across power loss.
#pragma once

#include <filesystem>
#include <string>

namespace mtp::sim {

class ResultsDir {
 public:
  explicit ResultsDir(std::filesystem::path final_dir);
  ~ResultsDir();
  ResultsDir(const ResultsDir&) = delete;
  ResultsDir& operator=(const ResultsDir&) = delete;

  // The path to write `name` to, inside the staging directory.
  std::filesystem::path staged(const std::string& name) const { return staging_ / name; }
  // Writes `content` to staged(name); throws std::runtime_error naming the file on failure.
  void write(const std::string& name, const std::string& content) const;
  void commit();
  const std::filesystem::path& final_dir() const { return final_; }

 private:
  std::filesystem::path final_, staging_;
  bool committed_ = false;
};

}  // namespace mtp::sim
