#include "sim/app/results_dir.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "sim/app/interrupt.h"
#include "sim/app/output_paths.h"

namespace mtp::sim {

namespace fs = std::filesystem;

namespace {

constexpr const char* kStagingMarker = ".mtpsim-staging";

// ".NAME.<tag>-PID" -> PID, or -1 when `entry` is not of that form.
long pid_of(const std::string& entry, const std::string& name, const std::string& tag) {
  const std::string prefix = "." + name + "." + tag + "-";
  if (entry.size() <= prefix.size() || entry.compare(0, prefix.size(), prefix) != 0) return -1;
  const std::string digits = entry.substr(prefix.size());
  if (digits.size() > 9 ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return -1;
  return std::strtol(digits.c_str(), nullptr, 10);
}

// Removes `dir` if it holds only plain files named in `names` (and is a real folder); otherwise leaves it.
void remove_owned(const fs::path& dir, const std::vector<std::string>& names) {
  std::error_code ec;
  if (!fs::is_directory(fs::symlink_status(dir, ec))) return;
  std::vector<fs::path> files;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (!fs::is_regular_file(it->symlink_status(ec)) ||
        std::find(names.begin(), names.end(), n) == names.end())
      return;
    files.push_back(it->path());
  }
  if (ec) return;
  for (const fs::path& f : files) fs::remove(f, ec);
  fs::remove(dir, ec);  // only if now empty
}

// Staging (and set-aside) folders of runs to `final` whose process is gone.
void clean_stale(const fs::path& parent, const std::string& name) {
  std::error_code ec;
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string entry = it->path().filename().string();
    if (const long pid = pid_of(entry, name, "partial");
        pid > 0 && pid != ::getpid() && !process_alive(pid)) {
      // A staging folder is ours only when it carries the marker.
      if (!fs::is_regular_file(fs::symlink_status(it->path() / kStagingMarker, ec))) continue;
      std::vector<std::string> names = default_result_files();
      names.push_back(kStagingMarker);
      for (const auto& e : fs::directory_iterator(it->path(), ec))
        names.push_back(e.path().filename().string());
      // Everything listed, but only plain files: remove_owned refuses folders and links.
      remove_owned(it->path(), names);
    } else if (const long old = pid_of(entry, name, "old");
               old > 0 && old != ::getpid() && !process_alive(old)) {
      const ResultsFolderCheck c = inspect_results_folder(it->path());
      if (c.mtpsim_results) remove_owned(it->path(), c.files);
    }
  }
}

constexpr const char* kLockHeader = "mtpsim results lock\n";

// Up to 512 bytes of the lock file open at `fd`.
std::string lock_text(int fd) {
  char buf[512];
  const ssize_t n = ::pread(fd, buf, sizeof buf, 0);
  return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
}

// The value after "`field` " on its own line of a lock file's text, or "".
std::string lock_field(const std::string& text, const std::string& field) {
  const std::string key = "\n" + field + " ";
  const auto at = text.find(key);
  if (at == std::string::npos) return {};
  const auto begin = at + key.size();
  return text.substr(begin, text.find('\n', begin) - begin);
}

// Who holds the lock whose file is open at `fd`: "another mtpsim run (pid N) is writing results there
// (staging folder .NAME.partial-N)".
std::string holder_of(int fd) {
  const std::string text = lock_text(fd);
  const std::string pid = lock_field(text, "pid"), staging = lock_field(text, "staging");
  std::string who = "another mtpsim run" + (pid.empty() ? std::string() : " (pid " + pid + ")") +
                    " is writing results there";
  if (!staging.empty()) who += " (staging folder " + staging + ")";
  return who;
}

// Locks the file `lock_path` (created if absent) and writes this run's pid and staging folder name into it;
// `lock_fd` then holds it. Throws OutputError naming the holder when another run has it.
void take_lock(int& lock_fd, const fs::path& lock_path, const std::string& shown,
               const std::string& staging) {
  const std::string where = "'" + shown + "': ";
  for (;;) {
    const int fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0)
      throw OutputError(where + "cannot write results there (creating the lock file " + lock_path.string() +
                        " failed: " + (errno == ELOOP ? "a symbolic link is there" : std::strerror(errno)) +
                        ")");
    struct stat held {};
    if (::fstat(fd, &held) != 0 || !S_ISREG(held.st_mode)) {
      ::close(fd);
      throw OutputError(where + lock_path.string() + " is not a file; mtpsim keeps its lock there");
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      const std::string who = err == EWOULDBLOCK ? holder_of(fd) : std::string();
      ::close(fd);
      if (err == EWOULDBLOCK)
        throw OutputError(where + who + "; wait for it to end, or choose another output folder");
      throw OutputError(where + "cannot lock " + lock_path.string() + ": " + std::strerror(err));
    }
    struct stat now {};
    if (::stat(lock_path.c_str(), &now) != 0 || now.st_ino != held.st_ino || now.st_dev != held.st_dev) {
      ::close(fd);  // its holder deleted it after we opened it: open the path again
      continue;
    }
    const std::string text = lock_text(fd);
    if (!text.empty() && text.rfind(kLockHeader, 0) != 0) {
      ::close(fd);
      throw OutputError(where + lock_path.string() +
                        " is not mtpsim's lock file; mtpsim does not overwrite it (remove it yourself)");
    }
    const std::string mine =
        std::string(kLockHeader) + "pid " + std::to_string(::getpid()) + "\nstaging " + staging + "\n";
    if (::ftruncate(fd, 0) != 0 ||
        ::pwrite(fd, mine.data(), mine.size(), 0) != static_cast<ssize_t>(mine.size())) {
      const int err = errno;
      ::unlink(lock_path.c_str());
      ::close(fd);
      throw OutputError(where + "cannot write results there (writing " + lock_path.string() +
                        " failed: " + std::strerror(err) + ")");
    }
    lock_fd = fd;
    return;
  }
}

}  // namespace

namespace {

void release_lock(int fd, const fs::path& path) {
  if (fd < 0) return;
  // Deleted while held: a run that opened it meanwhile finds, once it has the lock, that the path no
  // longer names its file, and opens it again. Only while the path still names this file.
  struct stat held {
  }, now{};
  if (::fstat(fd, &held) == 0 && ::stat(path.c_str(), &now) == 0 && now.st_ino == held.st_ino &&
      now.st_dev == held.st_dev)
    ::unlink(path.c_str());
  ::close(fd);
}

}  // namespace

ResultsDir::Lock::~Lock() {
  release_lock(fd, path);
}

FolderLock::FolderLock(const fs::path& dir, const std::string& shown, const std::string& staging) {
  fs::path final_dir = fs::absolute(dir).lexically_normal();
  if (final_dir.filename().empty()) final_dir = final_dir.parent_path();
  path_ = final_dir.parent_path() / lock_name(final_dir.filename().string());
  take_lock(fd_, path_, shown, staging);
}

FolderLock::~FolderLock() {
  release_lock(fd_, path_);
}

std::string lock_name(const std::string& name) {
  return "." + name + ".lock";
}

std::string staging_name(const std::string& name, long pid) {
  return "." + name + ".partial-" + std::to_string(pid);
}

ResultsDir::ResultsDir(fs::path final_dir, const std::vector<fs::path>& inputs)
    : shown_(std::move(final_dir)), inputs_(inputs) {
  check_results_folder(shown_, inputs_);
  final_ = fs::absolute(shown_).lexically_normal();
  if (final_.filename().empty()) final_ = final_.parent_path();
  const fs::path parent = final_.parent_path();
  const std::string name = final_.filename().string();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec || !fs::is_directory(parent))
    throw OutputError("'" + shown_.string() + "': cannot create its folder " + parent.string() + ": " +
                      (ec ? ec.message() : "not a folder"));
  staging_ = parent / staging_name(name, ::getpid());
  lock_.path = parent / lock_name(name);
  take_lock(lock_.fd, lock_.path, shown_.string(), staging_.filename().string());
  // Under the lock: no other run of this mtpsim writes to this folder now.
  clean_stale(parent, name);
  remove_owned(staging_, {kStagingMarker});  // a folder left by an earlier process with our pid
  if (!fs::create_directory(staging_, ec) || ec)
    throw OutputError("'" + shown_.string() + "': cannot write results there (creating a folder in " +
                      parent.string() + " failed: " + (ec ? ec.message() : "it exists") + ")");
  std::FILE* f = std::fopen((staging_ / kStagingMarker).c_str(), "wb");
  if (!f || std::fclose(f) != 0) {
    fs::remove(staging_, ec);
    throw OutputError("'" + shown_.string() + "': cannot write results there (" + parent.string() +
                      " refused a file)");
  }
}

ResultsDir::~ResultsDir() {
  if (!committed_) {
    std::vector<std::string> names = written_;
    names.push_back(kStagingMarker);
    remove_owned(staging_, names);
  }
}

fs::path ResultsDir::staged(const std::string& name) {
  if (name.empty() || name.find('/') != std::string::npos || name[0] == '.')
    throw std::logic_error("ResultsDir: not a plain file name: " + name);
  if (std::find(written_.begin(), written_.end(), name) == written_.end()) written_.push_back(name);
  return staging_ / name;
}

void ResultsDir::write(const std::string& name, const std::string& content) {
  const fs::path p = staged(name);
  const std::string shown = (shown_ / name).string();
  std::FILE* f = std::fopen(p.c_str(), "wb");
  if (!f) throw std::runtime_error(shown + ": cannot open for writing");
  const bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error(shown + ": write failed (disk full?)");
}

void ResultsDir::commit() {
  throw_if_interrupted();  // a run stopped by SIGINT or SIGTERM leaves no results
  // Checked again: the folder may have changed while the run went on.
  const ResultsFolderCheck c = inspect_results_folder(final_);
  if (!c.problem.empty())
    throw OutputError("'" + shown_.string() + "' " + c.problem +
                      " (it changed during the run); the results were not written");
  std::error_code ec;
  fs::remove(staging_ / kStagingMarker, ec);
  fs::path old;
  if (c.exists) {
    old = final_.parent_path() / ("." + final_.filename().string() + ".old-" + std::to_string(::getpid()));
    if (fs::exists(fs::symlink_status(old, ec))) remove_owned(old, c.files);
    fs::rename(final_, old, ec);
    if (ec)
      throw OutputError("'" + shown_.string() + "': cannot replace the earlier results: " + ec.message());
  }
  fs::rename(staging_, final_, ec);
  if (ec) {
    std::error_code restore_ec;
    if (!old.empty()) fs::rename(old, final_, restore_ec);  // put the earlier results back
    throw OutputError("'" + shown_.string() + "': cannot move the results into place: " + ec.message());
  }
  committed_ = true;
  if (!old.empty()) remove_owned(old, c.files);
}

}  // namespace mtp::sim
