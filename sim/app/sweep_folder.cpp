#include "sim/app/sweep_folder.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include <nlohmann/json.hpp>

#include "sim/app/output_paths.h"

namespace mtp::sim {

namespace fs = std::filesystem;

namespace {

std::string quote(const fs::path& p) {
  return "'" + p.string() + "'";
}

// ".NAME.partial-PID", ".NAME.old-PID", ".NAME.lock": what mtpsim leaves beside a folder NAME it writes.
bool is_leftover_of(const std::string& entry, const std::string& name) {
  const std::string dot = "." + name + ".";
  if (entry.rfind(dot, 0) != 0) return false;
  const std::string rest = entry.substr(dot.size());
  if (rest == "lock") return true;
  for (const char* tag : {"partial-", "old-"}) {
    const std::string t = tag;
    if (rest.rfind(t, 0) == 0 && rest.size() > t.size() &&
        std::all_of(rest.begin() + static_cast<long>(t.size()), rest.end(),
                    [](char c) { return c >= '0' && c <= '9'; }))
      return true;
  }
  return false;
}

bool listed(const std::vector<std::string>& names, const std::string& n) {
  return std::find(names.begin(), names.end(), n) != names.end();
}

// Throws unless `dir` (which exists) is this sweep's folder holding only what a sweep writes.
void check_existing(const fs::path& dir, const SweepIdentity& id, const std::vector<std::string>& run_ids) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  if (fs::is_symlink(st))
    throw OutputError(quote(dir) + ": a symbolic link is there; mtpsim does not write through it");
  if (!fs::is_directory(st))
    throw OutputError(quote(dir) +
                      ": a file is already there; mtpsim does not overwrite it (choose another -o)");
  nlohmann::json marker;
  try {
    std::ifstream in(dir / "sweep.json");
    if (!in) throw std::runtime_error("absent");
    in >> marker;
  } catch (const std::exception&) {
    throw OutputError(quote(dir) +
                      ": a folder mtpsim's sweep did not write (it has no sweep.json); mtpsim does "
                      "not write into it (choose another -o)");
  }
  if (marker.value("program", "") != "mtpsim" || marker.value("kind", "") != "sweep")
    throw OutputError(quote(dir) +
                      ": its sweep.json is not an mtpsim sweep's; mtpsim does not write into it");
  if (marker.value("config_hash", "") != id.hash)
    throw OutputError(quote(dir) + " holds another sweep (" + marker.value("config", "?") + ", config hash " +
                      marker.value("config_hash", "?") + "), not this one (" + id.config + ", config hash " +
                      id.hash + "): choose another -o");
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    bool ours = listed(sweep_folder_files(), n);
    for (const auto& f : sweep_folder_files()) ours = ours || (f != "points" && is_leftover_of(n, f));
    if (!ours)
      throw OutputError(quote(dir) + " holds " + quote(e.path().filename()) +
                        ", which mtpsim did not write; mtpsim does not write into it");
  }
  const fs::path points = dir / "points";
  if (!fs::exists(fs::symlink_status(points, ec))) return;
  if (!fs::is_directory(fs::symlink_status(points, ec)))
    throw OutputError(quote(points) + " is not a folder; mtpsim does not write into " + quote(dir));
  for (const auto& e : fs::directory_iterator(points, ec)) {
    const std::string n = e.path().filename().string();
    bool ours = listed(run_ids, n);
    if (!ours && n.size() > 1 && n[0] == '.')
      for (const auto& r : run_ids) ours = ours || is_leftover_of(n, r);
    if (!ours)
      throw OutputError(quote(points) + " holds " + quote(n) +
                        ", which is no run of this sweep; mtpsim does not "
                        "write into " +
                        quote(dir));
  }
}

fs::path staging_path(const fs::path& dir, const std::string& name) {
  return dir / ("." + name + ".partial-" + std::to_string(::getpid()));
}

// The staged files of sweeps to `dir` whose process is gone (under the folder's lock).
void remove_stale(const fs::path& dir) {
  std::error_code ec;
  for (const auto& f : sweep_folder_files()) {
    const std::string prefix = "." + f + ".partial-";
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const std::string n = e.path().filename().string();
      if (n.rfind(prefix, 0) != 0 || !is_leftover_of(n, f) || !fs::is_regular_file(e.symlink_status(ec)))
        continue;
      const long pid = std::strtol(n.c_str() + prefix.size(), nullptr, 10);
      if (pid != ::getpid() && !process_alive(pid)) fs::remove(e.path(), ec);
    }
  }
}

void write_whole(const fs::path& file, const std::string& content) {
  std::FILE* f = std::fopen(file.c_str(), "wb");
  if (!f) throw OutputError(quote(file) + ": cannot open for writing");
  const bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  if (std::fclose(f) != 0 || !ok) throw OutputError(quote(file) + ": write failed (disk full?)");
}

}  // namespace

SweepFolder::SweepFolder(fs::path dir, const SweepIdentity& id, const std::vector<std::string>& run_ids,
                         const std::vector<fs::path>& inputs)
    : shown_(std::move(dir)) {
  check_inputs_outside_folder(shown_, inputs);
  std::error_code ec;
  const fs::path abs = fs::absolute(shown_).lexically_normal();
  fs::create_directories(abs.parent_path(), ec);
  lock_ = std::make_unique<FolderLock>(shown_, shown_.string(), "");
  // Under the lock: no other sweep writes here now.
  if (fs::exists(fs::symlink_status(shown_, ec)) || fs::is_symlink(fs::symlink_status(shown_, ec))) {
    check_existing(shown_, id, run_ids);
    remove_stale(shown_);
  } else {
    if (!fs::create_directory(shown_, ec) || ec)
      throw OutputError(quote(shown_) +
                        ": cannot create the sweep folder: " + (ec ? ec.message() : "it exists"));
    const nlohmann::json marker = {{"program", "mtpsim"},       {"kind", "sweep"},
                                   {"version", MTPSIM_VERSION}, {"config", id.config},
                                   {"config_hash", id.hash},    {"files", sweep_folder_files()}};
    write_whole(staging_path(shown_, "sweep.json"), marker.dump(2) + "\n");
    fs::rename(staging_path(shown_, "sweep.json"), shown_ / "sweep.json", ec);
    if (ec) throw OutputError(quote(shown_ / "sweep.json") + ": " + ec.message());
  }
  fs::create_directory(shown_ / "points", ec);
  if (ec) throw OutputError(quote(shown_ / "points") + ": cannot create it: " + ec.message());
}

bool SweepFolder::finished(const std::string& run) const {
  return inspect_results_folder(point_dir(run)).mtpsim_results;
}

fs::path SweepFolder::staged(const std::string& name) const {
  const fs::path p = staging_path(shown_, name);
  std::error_code ec;
  fs::remove(p, ec);
  return p;
}

void SweepFolder::commit_file(const std::string& name) const {
  std::error_code ec;
  fs::rename(staging_path(shown_, name), shown_ / name, ec);
  if (ec) throw OutputError(quote(shown_ / name) + ": cannot move it into place: " + ec.message());
}

void SweepFolder::write_file(const std::string& name, const std::string& content) const {
  write_whole(staged(name), content);
  commit_file(name);
}

}  // namespace mtp::sim
