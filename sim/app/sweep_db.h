// sweep_db.h: a sweep's results gathered in one SQLite database, and its tidy CSV.
// Models: tables sweep (program, config, config_hash, axes), points (run, point, seed, a column per axis),
// statistics (run, statistic, value: summary.json's numbers), lines (rows.csv in long form) and
// point_statistics (point, statistic, seeds, mean, ci95_low, ci95_high: sweep_stats.h across seeds).
// Rows are keyed and added with INSERT OR IGNORE, so merging twice or overlapping shards duplicates
// nothing; a database of another sweep (another config_hash) is refused, naming both.
// Ignores: concurrent writers (a sweep holds its folder's lock; merge writes a new file and renames it).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/config/sweep_config.h"

struct sqlite3;

namespace mtp::sim {

// What makes two databases one sweep's: the hash of its config file and --set arguments.
struct SweepIdentity {
  std::string config;             // the config file as given
  std::string hash;               // 16 hex digits (FNV-1a of the file's bytes and the --set arguments)
  std::vector<std::string> axes;  // the keys the points set, in order
};

// One run of a sweep: a point with one seed, its results in points/<id>/.
struct SweepRun {
  std::string id;
  std::size_t point = 0;
  std::vector<config::SweepPoint::Value> values;
};

// The numbers a run's summary.json reports as statistics, flattened ("error_px.p95",
// "latency_spans_ms.app.mean", "presentation.frames_dropped"), sorted by name; counts left out.
std::vector<std::pair<std::string, double>> summary_statistics(const nlohmann::json& summary);

class SweepDb {
 public:
  // A new database at `file` (which must not exist) for the sweep `id`.
  static SweepDb create(const std::filesystem::path& file, const SweepIdentity& id);
  // An existing database mtpsim wrote; throws std::runtime_error naming the file otherwise.
  static SweepDb open(const std::filesystem::path& file);
  SweepDb(SweepDb&& o) noexcept;
  ~SweepDb();

  const SweepIdentity& identity() const { return id_; }
  // A run's row in points, its statistics (from summary.json) and its lines (rows.csv's text; "" for none).
  void add_run(const SweepRun& run, const nlohmann::json& summary, const std::string& rows_csv);
  // Every row of `other` not here yet; throws naming both when `other` is of another sweep.
  void merge_from(const std::filesystem::path& other);
  // Recomputes point_statistics from statistics.
  void update_point_statistics();
  // The tidy CSV: a row per point, columns point, the axes, seeds, then each statistic (its mean across
  // seeds, and with more than one seed per point its ci95_low and ci95_high).
  std::string tidy_csv() const;
  std::size_t run_count() const;

 private:
  SweepDb(sqlite3* db, std::filesystem::path file) : db_(db), file_(std::move(file)) {}
  void exec(const std::string& sql) const;
  sqlite3* db_ = nullptr;
  std::filesystem::path file_;
  SweepIdentity id_;
};

}  // namespace mtp::sim
