// config_toml.h: what config.cpp and its getters share inside sim/config.
// Models: the Document's toml++ tree, and how a toml++ node is named in messages (its type, its
// file:line:column). Internal: toml++ stays inside sim/config's .cpp files; nothing outside sim/config
// includes this.
// Ignores: what the keys mean (each reader's getters say).
#pragma once

#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>

#include <toml++/toml.h>

#include "sim/config/config.h"

namespace mtp::config {

struct Document::Impl {
  toml::table root;
  std::set<const toml::node*> used;
  std::map<const toml::node*, std::set<std::string>> asked;  // table -> keys asked for
  bool sweep_read = false;  // [sweep] checked and marked read (sweep_config.h)
};

namespace detail {

inline std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

inline const char* type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    default:
      return "nothing";
  }
}

// For a number that came as a string ("8ms", "10 s"): what was written, and that the unit is in the name.
inline std::string got_instead_of_number(const toml::node& n) {
  const auto* s = n.as_string();
  if (!s) return type_name(n);
  std::string v = s->get();
  if (v.size() > 40) v = v.substr(0, 40) + "...";
  return "a string (\"" + v +
         "\"; write the number alone, without quotes or unit: the unit is in the key's name)";
}

// The origin of a value given on the command line (Document::set): "--set table.key".
inline constexpr std::string_view kSetOrigin = "--set ";

// A node that came from the command line rather than the file.
inline bool from_command_line(const toml::source_region& src) {
  return src.path && src.path->rfind(kSetOrigin, 0) == 0;
}

inline std::string where(const std::filesystem::path& file, const toml::source_region& src) {
  if (from_command_line(src)) return *src.path;  // "--set table.key": its line and column mean nothing
  std::string s = file.string();
  if (src.begin.line > 0) s += ":" + std::to_string(src.begin.line) + ":" + std::to_string(src.begin.column);
  return s;
}

inline std::optional<double> as_number(const toml::node& n) {
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  if (const auto* f = n.as_floating_point()) return f->get();
  return std::nullopt;
}

// Puts `value` at the dotted `key` of `root`, replacing what is there; the tables it makes and the last
// key are located at `at`. Throws ConfigError "<origin>: ..." when a part of the key names a value that
// is not a table.
void place(toml::table& root, std::string_view key, toml::node&& value, const toml::source_region& at,
           const std::string& origin);

}  // namespace detail

}  // namespace mtp::config
