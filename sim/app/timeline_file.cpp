#include "sim/app/timeline_file.h"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "sim/app/output_paths.h"

namespace mtp::sim {

namespace fs = std::filesystem;

namespace {

// Simulated seconds as ns: a plain decimal (digits, an optional fraction of up to 9 digits), exactly.
std::optional<std::int64_t> seconds_as_ns(const std::string& s) {
  const std::size_t dot = s.find('.');
  const std::string whole = s.substr(0, dot), frac = dot == std::string::npos ? "" : s.substr(dot + 1);
  if ((whole.empty() && frac.empty()) || frac.size() > 9 || whole.size() > 9) return std::nullopt;
  for (const char c : whole + frac)
    if (c < '0' || c > '9') return std::nullopt;
  std::int64_t v = 0;
  for (const char c : whole) v = v * 10 + (c - '0');
  std::int64_t f = 0;
  for (std::size_t i = 0; i < 9; ++i) f = f * 10 + (i < frac.size() ? frac[i] - '0' : 0);
  return v * 1'000'000'000 + f;
}

fs::path resolved(const fs::path& p) {
  std::error_code ec;
  fs::path r = fs::weakly_canonical(fs::absolute(p), ec);
  return ec ? fs::absolute(p).lexically_normal() : r;
}

}  // namespace

std::optional<TimelineWindow> parse_timeline_window(const std::string& text, std::string& error) {
  const std::size_t comma = text.find(',');
  const auto begin = comma == std::string::npos ? std::nullopt : seconds_as_ns(text.substr(0, comma));
  const auto end = comma == std::string::npos ? std::nullopt : seconds_as_ns(text.substr(comma + 1));
  if (!begin || !end) {
    error = "expected START,END in simulated seconds (decimals such as 2,2.5)";
    return std::nullopt;
  }
  if (*begin >= *end) {
    error = "START must be before END";
    return std::nullopt;
  }
  return TimelineWindow{TimePoint::from_ns(*begin), TimePoint::from_ns(*end)};
}

TimelineFile::TimelineFile(fs::path file, const std::vector<fs::path>& inputs, const fs::path& results_dir)
    : file_(std::move(file)) {
  check_new_output_file(file_, inputs);
  const fs::path r = resolved(file_), dir = resolved(results_dir);
  auto d = dir.begin();
  auto f = r.begin();
  for (; d != dir.end() && f != r.end() && *d == *f; ++d, ++f) {
  }
  if (d == dir.end() || (d->empty() && std::next(d) == dir.end()))
    throw OutputError("'" + file_.string() + "': the timeline may not go inside the results folder '" +
                      results_dir.string() + "' (a run replaces that folder whole); choose another name");
  partial_ =
      file_.parent_path() / ("." + file_.filename().string() + ".partial-" + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove(partial_, ec);  // an earlier process's with our pid
  out_.open(partial_, std::ios::binary | std::ios::trunc);
  if (!out_)
    throw OutputError("'" + file_.string() + "': cannot write beside it (" + partial_.string() + ")");
}

TimelineFile::~TimelineFile() {
  if (out_.is_open()) out_.close();
  std::error_code ec;
  if (!published_) fs::remove(partial_, ec);
}

void TimelineFile::publish() {
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok || out_.fail()) throw std::runtime_error("cannot write '" + file_.string() + "' (disk full?)");
  if (::link(partial_.c_str(), file_.c_str()) != 0)
    throw std::runtime_error(
        "cannot write '" + file_.string() + "': " + std::strerror(errno) +
        (errno == EEXIST ? " (a file appeared there during the run; it is left as it was)" : ""));
  published_ = true;
  std::error_code ec;
  fs::remove(partial_, ec);
}

}  // namespace mtp::sim
