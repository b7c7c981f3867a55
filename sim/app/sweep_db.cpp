#include "sim/app/sweep_db.h"

#include <sqlite3.h>

#include <algorithm>
#include <charconv>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "sim/app/sweep_stats.h"

namespace mtp::sim {

namespace fs = std::filesystem;

namespace {

constexpr const char* kProgram = "mtpsim sweep database";
constexpr int kSchemaVersion = 1;

// The summary.json fields whose numbers are statistics.
constexpr const char* kStatisticFields[] = {"error_px",     "error_px_max",       "error_angle_px",
                                            "latency_ms",   "latency_spans_ms",   "prediction_horizon_ms",
                                            "presentation", "measured_refreshes", "events"};

void flatten(const nlohmann::json& j, const std::string& name,
             std::vector<std::pair<std::string, double>>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      if (it.key() != "count") flatten(*it, name + "." + it.key(), out);
  } else if (j.is_number()) {
    out.emplace_back(name, j.get<double>());
  }
}

std::string quote_id(const std::string& name) {
  std::string q = "\"";
  for (char c : name) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string number_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// A CSV field, quoted (RFC 4180) when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& v) {
  if (v.find_first_of(",\"\n\r") == std::string::npos) return v;
  std::string q = "\"";
  for (char c : v) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// A prepared statement, finalized at the end of its scope.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s_, nullptr) != SQLITE_OK)
      throw std::runtime_error(std::string("sqlite: ") + sqlite3_errmsg(db) + " in: " + sql);
  }
  ~Statement() { sqlite3_finalize(s_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  Statement& bind(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Statement& bind(int i, double v) {
    sqlite3_bind_double(s_, i, v);
    return *this;
  }
  Statement& bind(int i, std::int64_t v) {
    sqlite3_bind_int64(s_, i, v);
    return *this;
  }
  Statement& bind_null(int i) {
    sqlite3_bind_null(s_, i);
    return *this;
  }
  // Runs an insert or update to its end and resets it for the next binding.
  void run() {
    if (sqlite3_step(s_) != SQLITE_DONE)
      throw std::runtime_error(std::string("sqlite: ") + sqlite3_errmsg(db_));
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  bool row() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc != SQLITE_DONE) throw std::runtime_error(std::string("sqlite: ") + sqlite3_errmsg(db_));
    return false;
  }
  std::string text(int c) const {
    const auto* t = sqlite3_column_text(s_, c);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  double real(int c) const { return sqlite3_column_double(s_, c); }
  std::int64_t integer(int c) const { return sqlite3_column_int64(s_, c); }
  bool null(int c) const { return sqlite3_column_type(s_, c) == SQLITE_NULL; }
  int type(int c) const { return sqlite3_column_type(s_, c); }

 private:
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
};

sqlite3* open_db(const fs::path& file, int flags) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(file.c_str(), &db, flags, nullptr) != SQLITE_OK) {
    const std::string why = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw std::runtime_error(file.string() + ": cannot open the database: " + why);
  }
  return db;
}

std::map<std::string, std::string> meta_of(sqlite3* db, const std::string& schema, const fs::path& file) {
  std::map<std::string, std::string> m;
  try {
    Statement s(db, "SELECT key, value FROM " + schema + ".sweep");
    while (s.row()) m[s.text(0)] = s.text(1);
  } catch (const std::runtime_error&) {
    throw std::runtime_error(file.string() + ": not a sweep database mtpsim wrote (no sweep table)");
  }
  if (m["program"] != kProgram)
    throw std::runtime_error(file.string() + ": not a sweep database mtpsim wrote");
  return m;
}

SweepIdentity identity_of(std::map<std::string, std::string> m) {
  SweepIdentity id;
  id.config = m["config"];
  id.hash = m["config_hash"];
  id.axes = nlohmann::json::parse(m["axes"]).get<std::vector<std::string>>();
  return id;
}

}  // namespace

std::vector<std::pair<std::string, double>> summary_statistics(const nlohmann::json& summary) {
  std::vector<std::pair<std::string, double>> out;
  for (const char* f : kStatisticFields)
    if (summary.contains(f)) flatten(summary[f], f, out);
  std::sort(out.begin(), out.end());
  return out;
}

SweepDb::SweepDb(SweepDb&& o) noexcept : db_(o.db_), file_(std::move(o.file_)), id_(std::move(o.id_)) {
  o.db_ = nullptr;
}

SweepDb::~SweepDb() {
  if (db_) sqlite3_close(db_);
}

void SweepDb::exec(const std::string& sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string why = err ? err : "?";
    sqlite3_free(err);
    throw std::runtime_error(file_.string() + ": " + why);
  }
}

SweepDb SweepDb::create(const fs::path& file, const SweepIdentity& id) {
  SweepDb db(open_db(file, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE), file);
  db.id_ = id;
  std::string axes;
  for (const auto& a : id.axes) axes += ", " + quote_id(a);
  db.exec(
      "PRAGMA journal_mode = OFF; PRAGMA synchronous = OFF; BEGIN;"
      "CREATE TABLE sweep (key TEXT PRIMARY KEY, value TEXT NOT NULL);"
      "CREATE TABLE points (run TEXT PRIMARY KEY, point INTEGER NOT NULL, seed INTEGER NOT NULL" +
      axes +
      ");"
      "CREATE TABLE statistics (run TEXT NOT NULL, statistic TEXT NOT NULL, value REAL,"
      " PRIMARY KEY (run, statistic));"
      "CREATE TABLE lines (run TEXT NOT NULL, line INTEGER NOT NULL, physical INTEGER, eye TEXT NOT NULL,"
      " statistic TEXT NOT NULL, value REAL, PRIMARY KEY (run, line, eye, statistic));"
      "CREATE TABLE point_statistics (point INTEGER NOT NULL, statistic TEXT NOT NULL, seeds INTEGER NOT "
      "NULL,"
      " mean REAL, ci95_low REAL, ci95_high REAL, PRIMARY KEY (point, statistic));");
  Statement s(db.db_, "INSERT INTO sweep (key, value) VALUES (?, ?)");
  s.bind(1, std::string("program")).bind(2, std::string(kProgram)).run();
  s.bind(1, std::string("schema_version")).bind(2, std::to_string(kSchemaVersion)).run();
  s.bind(1, std::string("config")).bind(2, id.config).run();
  s.bind(1, std::string("config_hash")).bind(2, id.hash).run();
  s.bind(1, std::string("axes")).bind(2, nlohmann::json(id.axes).dump()).run();
  db.exec("COMMIT;");
  return db;
}

SweepDb SweepDb::open(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(file, ec)))
    throw std::runtime_error(file.string() + ": not a file (a sweep database was expected)");
  SweepDb db(open_db(file, SQLITE_OPEN_READWRITE), file);
  db.id_ = identity_of(meta_of(db.db_, "main", file));
  return db;
}

std::size_t SweepDb::run_count() const {
  Statement s(db_, "SELECT count(*) FROM points");
  s.row();
  return static_cast<std::size_t>(s.integer(0));
}

void SweepDb::add_run(const SweepRun& run, const nlohmann::json& summary, const std::string& rows_csv) {
  exec("BEGIN;");
  std::string cols, marks;
  for (const auto& a : id_.axes) {
    cols += ", " + quote_id(a);
    marks += ", ?";
  }
  Statement p(db_,
              "INSERT OR IGNORE INTO points (run, point, seed" + cols + ") VALUES (?, ?, ?" + marks + ")");
  p.bind(1, run.id)
      .bind(2, static_cast<std::int64_t>(run.point))
      .bind(3, summary.value("seed", std::int64_t{0}));
  for (std::size_t i = 0; i < id_.axes.size(); ++i) {
    const int col = static_cast<int>(4 + i);
    p.bind_null(col);
    for (const auto& v : run.values)
      if (v.key == id_.axes[i]) {
        if (v.is_number)
          p.bind(col, v.number);
        else
          p.bind(col, v.shown);
      }
  }
  p.run();
  Statement st(db_, "INSERT OR IGNORE INTO statistics (run, statistic, value) VALUES (?, ?, ?)");
  for (const auto& [name, value] : summary_statistics(summary))
    st.bind(1, run.id).bind(2, name).bind(3, value).run();
  std::istringstream in(rows_csv);
  std::string header, line;
  std::getline(in, header);
  std::vector<std::string> names;
  {
    std::stringstream hs(header);
    std::string c;
    while (std::getline(hs, c, ',')) names.push_back(c);
  }
  Statement ln(
      db_,
      "INSERT OR IGNORE INTO lines (run, line, physical, eye, statistic, value) VALUES (?, ?, ?, ?, ?, ?)");
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cells.push_back(c);
    std::int64_t at = 0, physical = 0;
    std::string eye;
    for (std::size_t i = 0; i < names.size() && i < cells.size(); ++i) {
      if (names[i] == "line") at = std::stoll(cells[i]);
      if (names[i] == "physical") physical = std::stoll(cells[i]);
      if (names[i] == "eye") eye = cells[i];
    }
    for (std::size_t i = 0; i < names.size() && i < cells.size(); ++i) {
      if (names[i] == "line" || names[i] == "physical" || names[i] == "eye") continue;
      ln.bind(1, run.id).bind(2, at).bind(3, physical).bind(4, eye).bind(5, names[i]);
      if (cells[i].empty())
        ln.bind_null(6);
      else
        ln.bind(6, std::stod(cells[i]));
      ln.run();
    }
  }
  exec("COMMIT;");
}

void SweepDb::merge_from(const fs::path& other) {
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(other, ec)))
    throw std::runtime_error(other.string() + ": not a file (a sweep database was expected)");
  {
    Statement a(db_, "ATTACH DATABASE ? AS other");
    a.bind(1, other.string()).run();
  }
  try {
    const SweepIdentity theirs = identity_of(meta_of(db_, "other", other));
    if (theirs.hash != id_.hash)
      throw std::runtime_error(other.string() + " is of another sweep (" + theirs.config + ", config hash " +
                               theirs.hash + ") than " + file_.string() + " (" + id_.config +
                               ", config hash " + id_.hash + "): shards of different sweeps are not merged");
    exec(
        "BEGIN;"
        "INSERT OR IGNORE INTO points SELECT * FROM other.points;"
        "INSERT OR IGNORE INTO statistics SELECT * FROM other.statistics;"
        "INSERT OR IGNORE INTO lines SELECT * FROM other.lines;"
        "COMMIT;");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK; DETACH DATABASE other;", nullptr, nullptr, nullptr);
    throw;
  }
  exec("DETACH DATABASE other;");
}

void SweepDb::update_point_statistics() {
  exec("BEGIN; DELETE FROM point_statistics;");
  Statement q(db_,
              "SELECT p.point, s.statistic, s.value FROM statistics s JOIN points p ON p.run = s.run "
              "WHERE s.value IS NOT NULL ORDER BY p.point, s.statistic, p.run");
  Statement ins(db_,
                "INSERT INTO point_statistics (point, statistic, seeds, mean, ci95_low, ci95_high) "
                "VALUES (?, ?, ?, ?, ?, ?)");
  auto flush = [&](std::int64_t point, const std::string& stat, const std::vector<double>& values) {
    if (values.empty()) return;
    const SeedInterval iv = seed_interval(values);
    ins.bind(1, point).bind(2, stat).bind(3, std::int64_t{iv.n}).bind(4, iv.mean);
    if (iv.low) ins.bind(5, *iv.low).bind(6, *iv.high);
    ins.run();
  };
  std::int64_t point = -1;
  std::string stat;
  std::vector<double> values;
  while (q.row()) {
    if (q.integer(0) != point || q.text(1) != stat) {
      flush(point, stat, values);
      values.clear();
      point = q.integer(0);
      stat = q.text(1);
    }
    values.push_back(q.real(2));
  }
  flush(point, stat, values);
  exec("COMMIT;");
}

std::string SweepDb::tidy_csv() const {
  // The statistics every point has, in name order; and the most seeds any point has.
  std::vector<std::string> stats;
  {
    Statement s(db_, "SELECT DISTINCT statistic FROM point_statistics ORDER BY statistic");
    while (s.row()) stats.push_back(s.text(0));
  }
  std::int64_t max_seeds = 1;
  {
    Statement s(db_, "SELECT max(seeds) FROM point_statistics");
    if (s.row() && !s.null(0)) max_seeds = s.integer(0);
  }
  std::ostringstream out;
  out << "point";
  for (const auto& a : id_.axes) out << "," << csv_field(a);
  out << ",seeds";
  for (const auto& st : stats) {
    out << "," << st;
    if (max_seeds > 1) out << "," << st << ".ci95_low," << st << ".ci95_high";
  }
  out << "\n";
  std::string cols;
  for (const auto& a : id_.axes) cols += ", " + quote_id(a);
  Statement pts(db_, "SELECT point, count(*)" + cols + " FROM points GROUP BY point ORDER BY point");
  while (pts.row()) {
    const std::int64_t point = pts.integer(0);
    out << point;
    for (std::size_t i = 0; i < id_.axes.size(); ++i) {
      const int c = static_cast<int>(2 + i);
      out << ",";
      if (pts.type(c) == SQLITE_FLOAT || pts.type(c) == SQLITE_INTEGER)
        out << number_text(pts.real(c));
      else if (!pts.null(c))
        out << csv_field(pts.text(c));
    }
    out << "," << pts.integer(1);
    std::map<std::string, std::vector<std::string>> row;
    Statement v(db_, "SELECT statistic, mean, ci95_low, ci95_high FROM point_statistics WHERE point = ?");
    v.bind(1, point);
    while (v.row())
      row[v.text(0)] = {number_text(v.real(1)), v.null(2) ? "" : number_text(v.real(2)),
                        v.null(3) ? "" : number_text(v.real(3))};
    for (const auto& st : stats) {
      const auto it = row.find(st);
      out << "," << (it == row.end() ? "" : it->second[0]);
      if (max_seeds > 1)
        out << "," << (it == row.end() ? "" : it->second[1]) << "," << (it == row.end() ? "" : it->second[2]);
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace mtp::sim
