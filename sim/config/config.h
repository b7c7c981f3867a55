// config.h: strict, located access to an experiment's TOML file.
//
// Models: a parsed document and views of its tables. Every value is read through a typed getter with an
// explicit default (or as required), checked for type and range; every failure throws ConfigError with
// "file:line:column: key 'a.b': problem". After reading, check_all_used() rejects any key nobody asked
// for (a misspelling, or a key of another section), naming the keys that table accepts. Each value
// read, defaults included, is recorded, so results can carry the config as it was read. toml++ stays
// inside config.cpp. Ignores: TOML dates and times (no parameter uses them).
#pragma once

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/core/time.h"

namespace mtp::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An allowed interval of values, closed or open at each end.
struct Range {
  double min = -1e308, max = 1e308;
  bool min_open = false, max_open = false;
  static Range any() { return {}; }
  static Range positive() { return {0.0, 1e308, true, false}; }
  static Range non_negative() { return {0.0, 1e308, false, false}; }
  static Range at_least(double lo) { return {lo, 1e308, false, false}; }
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range half_open(double lo, double hi) { return {lo, hi, false, true}; }  // [lo, hi)
  bool contains(double v) const;
  std::string describe() const;  // "> 0", "in [0, 1]"
};

class Document;

// A view of one table of a Document. Cheap to copy; valid while its Document lives.
class Table {
 public:
  double get_double(std::string_view key, double def, Range r = Range::any()) const;
  double require_double(std::string_view key, Range r = Range::any()) const;
  std::int64_t get_int(std::string_view key, std::int64_t def, Range r = Range::any()) const;
  std::int64_t require_int(std::string_view key, Range r = Range::any()) const;
  bool get_bool(std::string_view key, bool def) const;
  std::string get_string(std::string_view key, std::string_view def) const;
  std::string require_string(std::string_view key) const;
  // A string that must be one of `choices`.
  std::string get_choice(std::string_view key, std::string_view def,
                         std::initializer_list<std::string_view> choices) const;
  std::string require_choice(std::string_view key, std::initializer_list<std::string_view> choices) const;
  // A duration given in milliseconds (the key ends in _ms by convention), rounded to the nearest ns.
  Duration get_ms(std::string_view key, double def_ms, Range r = Range::non_negative()) const;
  // An array of numbers; `size` > 0 requires exactly that many.
  std::vector<double> get_doubles(std::string_view key, std::vector<double> def, std::size_t size = 0,
                                  Range r = Range::any()) const;
  // A path, resolved against the directory of the config file.
  std::filesystem::path get_path(std::string_view key, std::string_view def) const;
  std::filesystem::path require_path(std::string_view key) const;

  bool has(std::string_view key) const;
  // A sub-table. table() reads an absent table as empty (every key takes its default);
  // optional_table() returns nullopt when it is absent.
  Table table(std::string_view key) const;
  std::optional<Table> optional_table(std::string_view key) const;
  // Every element of an array of tables ([[key]]), possibly none.
  std::vector<Table> tables(std::string_view key) const;

  // Throws a ConfigError located at `key` (or at this table when the key is absent).
  [[noreturn]] void fail(std::string_view key, std::string_view problem) const;
  std::string path() const { return path_; }  // "display" or "display.panel"; "" for the root
  const std::filesystem::path& file() const;

 private:
  friend class Document;
  Table(Document* doc, const void* node, std::string path) : doc_(doc), node_(node), path_(std::move(path)) {}
  const void* find(std::string_view key) const;  // toml::node*, marks the key as asked for
  std::string full_key(std::string_view key) const;
  void record(std::string_view key, nlohmann::json value) const;

  Document* doc_;
  const void* node_;  // toml::table*, or nullptr for an absent optional table (all defaults)
  std::string path_;
};

class Document {
 public:
  // Throws ConfigError naming the file (and line, for syntax errors).
  static std::unique_ptr<Document> load(const std::filesystem::path& file);
  static std::unique_ptr<Document> parse(std::string_view text, const std::filesystem::path& file_name);
  ~Document();

  Table root();
  // Throws ConfigError for a key that no getter asked for, naming its line and the keys its table takes.
  void check_all_used() const;
  // Every value read (defaults included), as nested JSON: the config as the run used it.
  const nlohmann::json& as_read() const { return as_read_; }
  const std::filesystem::path& file() const { return file_; }

 private:
  friend class Table;
  Document();
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::filesystem::path file_;
  nlohmann::json as_read_ = nlohmann::json::object();
};

}  // namespace mtp::config
