// config.h: strict, located access to an experiment's TOML file.
// Models: a parsed document and views of its tables. Every value is read through a typed getter with an
// explicit default (or as required), checked for type and range; every failure throws ConfigError with
// "file:line:column: key 'a.b': problem". After reading, check_all_used() rejects any key nobody asked
// for, naming the keys that table accepts. Each value read, defaults included, is recorded (as_read).
// Each getter takes a `doc`, the key's meaning, for the key tables (sim/config/key_schema.h).
// Ignores: TOML dates and times (no parameter uses them). toml++ stays inside sim/config's .cpp files
// (bounds: config_bounds.h; getters: config_getters.cpp; toml++ shared: config_toml.h).
#pragma once

#include <array>
#include <cstddef>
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

#include "sim/config/key_schema.h"
#include "sim/core/enum_names.h"
#include "sim/core/parameters.h"
#include "sim/core/time.h"

namespace mtp::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Range (the allowed interval of a number) is sim/core/parameters.h's.
using mtp::Range;

class Document;

// A view of one table of a Document. Cheap to copy; valid while its Document lives. It is the Parameters
// the stages' factories read (sim/core/parameters.h).
class Table : public Parameters {
 public:
  // Every getter's last argument, `doc`, is the key's meaning for the key tables (see Schema).
  double get_double(std::string_view key, double def, Range r = Range::any(),
                    std::string_view doc = {}) const override;
  double require_double(std::string_view key, Range r = Range::any(),
                        std::string_view doc = {}) const override;
  // A number that has no default: nullopt when absent.
  std::optional<double> optional_double(std::string_view key, Range r = Range::any(),
                                        std::string_view doc = {}) const;
  std::int64_t get_int(std::string_view key, std::int64_t def, Range r = Range::any(),
                       std::string_view doc = {}) const override;
  std::int64_t require_int(std::string_view key, Range r = Range::any(),
                           std::string_view doc = {}) const override;
  bool get_bool(std::string_view key, bool def, std::string_view doc = {}) const override;
  std::string get_string(std::string_view key, std::string_view def,
                         std::string_view doc = {}) const override;
  std::string require_string(std::string_view key, std::string_view doc = {}) const;
  // A string that must be one of `choices` (and get_choice of a brace list, get_enum: Parameters').
  using Parameters::get_choice;
  std::string get_choice(std::string_view key, std::string_view def,
                         std::span<const std::string_view> choices, std::string_view doc = {}) const override;
  std::string require_choice(std::string_view key, std::initializer_list<std::string_view> choices,
                             std::string_view doc = {}) const;
  template <class E, std::size_t N>
  E require_enum(std::string_view key, const EnumNames<E, N>& names, std::string_view doc = {}) const {
    std::array<std::string_view, N> choices;
    for (std::size_t i = 0; i < N; ++i) choices[i] = names[i].second;
    note(key, "string", "required", join_choices(choices.data(), N), doc);
    if (!has(key)) fail(key, "missing required key (one of " + quoted_list(choices.data(), N) + ")");
    return *value_of(names, choice(key, "", choices.data(), N));
  }
  // A duration given in milliseconds (the key ends in _ms by convention), rounded to the nearest ns.
  Duration get_ms(std::string_view key, double def_ms, Range r = Range::non_negative(),
                  std::string_view doc = {}) const override;
  // An array of numbers; `size` > 0 requires exactly that many.
  std::vector<double> get_doubles(std::string_view key, std::vector<double> def, std::size_t size = 0,
                                  Range r = Range::any(), std::string_view doc = {}) const;
  // A path, resolved against the directory of the config file (a --set path: the working directory).
  std::filesystem::path get_path(std::string_view key, std::string_view def, std::string_view doc = {}) const;
  std::filesystem::path require_path(std::string_view key, std::string_view doc = {}) const override;

  // While the returned guard lives, the keys this Document's readers ask for are recorded as read only
  // when `condition` holds (`kind = "trace"`). A no-op without a Schema.
  [[nodiscard]] When applies_when(std::string_view condition) const override;

  bool has(std::string_view key) const override;
  // The string a key holds as written (a path before it is resolved); "" when absent or not a string.
  std::string as_written(std::string_view key) const;
  // A sub-table. table() reads an absent table as empty (every key takes its default);
  // optional_table() returns nullopt when it is absent.
  Table table(std::string_view key) const;
  std::optional<Table> optional_table(std::string_view key) const;
  // Every element of an array of tables ([[key]]), possibly none.
  std::vector<Table> tables(std::string_view key) const;

  // Throws a ConfigError located at `key` (or at this table when the key is absent).
  [[noreturn]] void fail(std::string_view key, std::string_view problem) const override;
  std::string path() const { return path_; }  // "display" or "display.panel"; "" for the root
  const std::filesystem::path& file() const;

 private:
  friend class Document;
  Table(Document* doc, const void* node, std::string path) : doc_(doc), node_(node), path_(std::move(path)) {}
  const void* find(std::string_view key) const;  // toml::node*, marks the key as asked for
  std::string full_key(std::string_view key) const;
  void record(std::string_view key, nlohmann::json value) const;
  // Records the key in the Document's Schema, if it has one.
  void note(std::string_view key, std::string_view type, std::string def, std::string allowed,
            std::string_view doc) const;
  static std::string quote(std::string_view s) { return "\"" + std::string(s) + "\""; }
  static std::string join_choices(const std::string_view* choices, std::size_t n);
  static std::string quoted_list(const std::string_view* choices, std::size_t n);  // "a", "b"
  double number(std::string_view key, double def, Range r) const;
  std::int64_t integer(std::string_view key, std::int64_t def, Range r) const;
  std::string string(std::string_view key, std::string_view def) const;
  std::string choice(std::string_view key, std::string_view def, const std::string_view* choices,
                     std::size_t n) const;
  // A path as written at `key`, resolved (from the file's folder, or the working directory for --set).
  std::filesystem::path resolve(std::string_view key, const std::string& written) const;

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
  // From now on every key asked for is also recorded in `schema` (which must outlive the reads).
  void record_schema(Schema* schema) { schema_ = schema; }
  // `--set table.key=VALUE` (sim/config/overrides.cpp): VALUE, parsed as TOML, replaces what the file says
  // at table.key (tables made as needed) and is then read and checked like the file's values. Messages
  // locate it at "--set table.key"; a relative path it gives resolves from the working directory, not
  // the file's folder. Throws ConfigError naming the argument when it is not table.key=VALUE with VALUE
  // one TOML value.
  void set(std::string_view arg);

  // The toml++ tree, for sim/config's own .cpp files (config_toml.h defines it).
  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  friend class Table;
  Document();
  Schema* schema_ = nullptr;
  std::unique_ptr<Impl> impl_;
  std::filesystem::path file_;
  nlohmann::json as_read_ = nlohmann::json::object();
};

}  // namespace mtp::config
