// overrides.cpp: values set from outside the file (Document::set, `--set table.key=VALUE`), and the rule
// that puts a node at a dotted key, which a sweep's points use too (sweep_config.cpp).
#include <algorithm>
#include <string>
#include <vector>

#include "sim/config/config_bounds.h"
#include "sim/config/config_toml.h"

namespace mtp::config {

namespace detail {

namespace {

// "a.b.c" -> {"a", "b", "c"}; empty when a part is empty or holds anything but [A-Za-z0-9_-].
std::vector<std::string> key_parts(std::string_view key) {
  std::vector<std::string> parts(1);
  for (char c : key) {
    if (c == '.') {
      if (parts.back().empty()) return {};
      parts.emplace_back();
    } else if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
               c == '-') {
      parts.back() += c;
    } else {
      return {};
    }
  }
  if (parts.back().empty()) return {};
  return parts;
}

}  // namespace

void place(toml::table& root, std::string_view key, toml::node&& value, const toml::source_region& at,
           const std::string& origin) {
  const std::vector<std::string> parts = key_parts(key);
  if (parts.size() < 2)
    throw ConfigError(origin + ": '" + std::string(key) +
                      "' is not a key of a table (table.key, e.g. display.refresh_hz)");
  toml::table* t = &root;
  std::string so_far;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    so_far += (i ? "." : "") + parts[i];
    toml::node* n = t->get(parts[i]);
    if (!n) {
      n = &t->insert_or_assign(toml::key(parts[i], at), toml::table{}).first->second;
    }
    if (!n->is_table())
      throw ConfigError(origin + ": '" + so_far + "' is " + type_name(*n) + " (at " +
                        (n->source().path ? *n->source().path : std::string("?")) + ":" +
                        std::to_string(n->source().begin.line) + "), not a table");
    t = n->as_table();
  }
  value.visit([&](auto& v) { t->insert_or_assign(toml::key(parts.back(), at), std::move(v)); });
}

}  // namespace detail

void Document::set(std::string_view arg) {
  const auto eq = arg.find('=');
  std::string key(arg.substr(0, eq));  // "table.key" or, as TOML writes a line, "table.key "
  key.erase(key.find_last_not_of(" \t") + 1);
  key.erase(0, key.find_first_not_of(" \t"));
  if (eq == std::string_view::npos || key.empty())
    throw ConfigError("--set '" + std::string(arg) +
                      "': expected table.key=VALUE, VALUE as TOML writes it (60, true, \"text\", [1, 2])");
  const std::string origin = std::string(detail::kSetOrigin) + key;
  const std::string text = "value = " + std::string(arg.substr(eq + 1));
  if (arg.substr(eq + 1).find_first_of("\n\r") != std::string_view::npos)
    throw ConfigError(origin + ": the value spans lines; give one TOML value");
  check_bounds(text, origin);
  toml::table parsed;
  try {
    parsed = toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    throw ConfigError(origin + ": '" + std::string(arg.substr(eq + 1)) + "' is not a TOML value (" +
                      std::string(e.description()) + "); a string takes quotes: --set '" + key +
                      "=\"text\"'");
  }
  toml::node* v = parsed.get("value");
  if (!v || parsed.size() != 1)
    throw ConfigError(origin + ": '" + std::string(arg.substr(eq + 1)) + "' is not one TOML value");
  const toml::source_region at = v->source();
  detail::place(impl_->root, key, std::move(*v), at, origin);
}

}  // namespace mtp::config
