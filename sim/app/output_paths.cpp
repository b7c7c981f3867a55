#include "sim/app/output_paths.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <fstream>
#include <system_error>

#include <nlohmann/json.hpp>

namespace mtp::sim {

namespace fs = std::filesystem;

namespace {

// The absolute, link-free form of `p` (the part that does not exist yet kept as written).
fs::path resolved(const fs::path& p) {
  std::error_code ec;
  fs::path r = fs::weakly_canonical(fs::absolute(p, ec), ec);
  if (ec) r = fs::absolute(p).lexically_normal();
  return r;
}

// `inner` is `outer` or lies inside it (both resolved).
bool is_within(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

std::string quote(const fs::path& p) {
  return "'" + p.string() + "'";
}

void check_inputs_outside(const fs::path& out, const std::vector<fs::path>& inputs, const char* what) {
  const fs::path r = resolved(out);
  for (const fs::path& in : inputs) {
    if (in.empty()) continue;
    const fs::path ri = resolved(in);
    if (ri == r)
      throw OutputError(quote(out) + ": the " + std::string(what) + " is an input of this run (" +
                        in.string() + "); choose another output");
    if (is_within(ri, r))
      throw OutputError(quote(out) + ": the " + std::string(what) + " holds an input of this run (" +
                        in.string() + "); choose another output");
  }
}

// The folder a new entry `p` would be created in.
fs::path parent_of(const fs::path& p) {
  const fs::path a = fs::absolute(p).lexically_normal();
  fs::path parent = a.filename().empty() ? a.parent_path().parent_path() : a.parent_path();
  return parent.empty() ? fs::path("/") : parent;
}

}  // namespace

void check_inputs_outside_folder(const fs::path& dir, const std::vector<fs::path>& inputs) {
  check_inputs_outside(dir, inputs, "output folder");
}

bool process_alive(long pid) {
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

void check_new_output_file(const fs::path& out, const std::vector<fs::path>& inputs) {
  if (out.empty()) throw OutputError("the output file name is empty");
  check_inputs_outside(out, inputs, "output file");
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(out, ec);
  if (fs::exists(st) || fs::is_symlink(st)) {
    const char* kind = fs::is_directory(st) ? "a folder" : fs::is_symlink(st) ? "a symbolic link" : "a file";
    throw OutputError(quote(out) + ": " + kind +
                      " is already there; mtpsim does not overwrite it (remove it or choose another name)");
  }
  const fs::path parent = parent_of(out);
  if (!fs::is_directory(parent, ec))
    throw OutputError(quote(out) + ": the folder " + quote(parent) + " does not exist");
  if (::access(parent.c_str(), W_OK | X_OK) != 0)
    throw OutputError(quote(out) + ": the folder " + quote(parent) + " is not writable");
}

ResultsFolderCheck inspect_results_folder(const fs::path& dir) {
  ResultsFolderCheck c;
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  if (!fs::exists(st) && !fs::is_symlink(st)) return c;
  c.exists = true;
  if (fs::is_symlink(st)) {
    c.problem = "is a symbolic link (to " + fs::read_symlink(dir, ec).string() + "), not a results folder";
    return c;
  }
  if (!fs::is_directory(st)) {
    c.problem = fs::is_regular_file(st) ? "is an existing file, not a results folder"
                                        : "is a device, FIFO or socket, not a results folder";
    return c;
  }
  // The marker: an mtpsim summary.json, listing the files it wrote.
  const fs::path summary = dir / "summary.json";
  std::vector<std::string> owned;
  {
    const fs::file_status ss = fs::symlink_status(summary, ec);
    if (!fs::is_regular_file(ss) || fs::file_size(summary, ec) > (64u << 20)) {
      c.problem = "is a folder that mtpsim did not write (it has no mtpsim summary.json)";
    } else {
      std::ifstream in(summary, std::ios::binary);
      const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
      if (!j.is_object() || j.value("program", std::string()) != "mtpsim") {
        c.problem = "is a folder that mtpsim did not write (its summary.json is not mtpsim's)";
      } else if (j.contains("files") && j["files"].is_array()) {
        for (const auto& f : j["files"])
          if (f.is_string()) owned.push_back(f.get<std::string>());
      } else {
        owned = default_result_files();
      }
    }
  }
  std::vector<std::string> foreign;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const bool plain_file = fs::is_regular_file(it->symlink_status(ec));
    if (plain_file && std::find(owned.begin(), owned.end(), name) != owned.end()) {
      c.files.push_back(name);
    } else {
      foreign.push_back(name);
    }
  }
  if (ec) {
    c.problem = "cannot be listed: " + ec.message();
    return c;
  }
  if (!foreign.empty()) {
    std::sort(foreign.begin(), foreign.end());
    std::string list;
    for (std::size_t i = 0; i < foreign.size() && i < 5; ++i) list += (i ? ", " : "") + foreign[i];
    if (foreign.size() > 5) list += ", … (" + std::to_string(foreign.size()) + " entries)";
    if (c.problem.empty())
      c.problem = "is an mtpsim results folder that also holds files mtpsim did not write";
    c.problem += ": " + list;
    return c;
  }
  if (c.problem.empty()) c.mtpsim_results = true;
  return c;
}

void check_results_folder(const fs::path& dir, const std::vector<fs::path>& inputs) {
  if (dir.empty()) throw OutputError("the results folder name is empty");
  const fs::path a = fs::absolute(dir).lexically_normal();
  if (a == a.root_path()) throw OutputError(quote(dir) + ": the root folder cannot be a results folder");
  check_inputs_outside(dir, inputs, "results folder");
  const ResultsFolderCheck c = inspect_results_folder(dir);
  if (!c.problem.empty())
    throw OutputError(quote(dir) + " " + c.problem +
                      "; mtpsim replaces only its own results (choose another -o, or remove it yourself)");
}

}  // namespace mtp::sim
