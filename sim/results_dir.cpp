#include "sim/results_dir.h"

#include <unistd.h>

#include <cstdio>
#include <stdexcept>
#include <system_error>

namespace mtp::sim {

namespace fs = std::filesystem;

ResultsDir::ResultsDir(fs::path final_dir) : final_(std::move(final_dir)) {
  if (final_.filename().empty()) final_ = final_.parent_path();
  const fs::path parent = final_.has_parent_path() ? final_.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw std::runtime_error(parent.string() + ": cannot create the results directory: " + ec.message());
  staging_ = parent / ("." + final_.filename().string() + ".partial-" + std::to_string(::getpid()));
  fs::remove_all(staging_, ec);
  fs::create_directory(staging_, ec);
  if (ec) throw std::runtime_error(staging_.string() + ": cannot create: " + ec.message());
}

ResultsDir::~ResultsDir() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

void ResultsDir::write(const std::string& name, const std::string& content) const {
  const fs::path p = staged(name);
  std::FILE* f = std::fopen(p.c_str(), "wb");
  if (!f) throw std::runtime_error(p.string() + ": cannot open for writing");
  const bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error(p.string() + ": write failed");
}

void ResultsDir::commit() {
  std::error_code ec;
  fs::path old;
  if (fs::exists(final_)) {
    old = final_.parent_path() / ("." + final_.filename().string() + ".old-" + std::to_string(::getpid()));
    fs::remove_all(old, ec);
    fs::rename(final_, old, ec);
    if (ec) throw std::runtime_error(final_.string() + ": cannot replace the existing results: " + ec.message());
  }
  fs::rename(staging_, final_, ec);
  if (ec) {
    std::error_code restore_ec;
    if (!old.empty()) fs::rename(old, final_, restore_ec);  // put the earlier results back
    throw std::runtime_error(final_.string() + ": cannot move the results into place: " + ec.message());
  }
  committed_ = true;
  if (!old.empty()) fs::remove_all(old, ec);
}

}  // namespace mtp::sim
