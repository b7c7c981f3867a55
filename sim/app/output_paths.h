// output_paths.h: where mtpsim may write, checked before any work.
// Models the one rule every command that writes follows: never delete or overwrite a file mtpsim did not
// write. A new output file may not exist yet nor be an input; a results folder may be absent or one that
// mtpsim wrote (its summary.json says `"program": "mtpsim"` and lists in `"files"` all it holds); no
// input may lie at or inside an output. Paths are compared after resolving links and `..`
// (weakly_canonical), so `-o "$PWD"` and `-o ../here` are recognised.
// Ignores: a file changed by another process between the check and the write (ResultsDir checks again
// before it replaces anything).
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace mtp::sim {

// An output location that would destroy data, or cannot be written. The message names the path as the
// user gave it and what is in the way.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The files a results folder of this version writes; a folder written before summary.json listed its
// files holds only these.
inline const std::vector<std::string>& default_result_files() {
  static const std::vector<std::string> names = {"summary.json", "frames.csv", "rows.csv", "bands.csv"};
  return names;
}

// Throws OutputError unless `out` does not exist (nor as a dangling symbolic link), is not an input, and
// its folder exists and is writable.
void check_new_output_file(const std::filesystem::path& out,
                           const std::vector<std::filesystem::path>& inputs);

// What a results folder holds, as judged by its marker.
struct ResultsFolderCheck {
  bool exists = false;             // something is at the path
  bool mtpsim_results = false;     // a folder with an mtpsim summary.json and nothing else
  std::vector<std::string> files;  // its files (when mtpsim_results), summary.json included
  std::string problem;             // why it is not replaceable, naming what is there (otherwise empty)
};
ResultsFolderCheck inspect_results_folder(const std::filesystem::path& dir);

// Throws OutputError unless `dir` may receive results: absent, or mtpsim's results holding nothing
// else; no input at or inside it.
void check_results_folder(const std::filesystem::path& dir, const std::vector<std::filesystem::path>& inputs);

// Throws OutputError when an input lies at or inside the folder `dir` (a sweep's folder, checked by its
// own marker: sweep_folder.h).
void check_inputs_outside_folder(const std::filesystem::path& dir,
                                 const std::vector<std::filesystem::path>& inputs);

// True when process `pid` is still running (kill(pid, 0) succeeds or fails with EPERM).
bool process_alive(long pid);

}  // namespace mtp::sim
