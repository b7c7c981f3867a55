#include "sim/config/config.h"

#include <algorithm>
#include <cmath>

#include "sim/config/config_toml.h"

// The strict getters (sim/config/config.h's Table): each checks type and range, records the value read
// and, with a Schema, the key.

namespace mtp::config {

using detail::as_number;
using detail::format_number;
using detail::got_instead_of_number;
using detail::type_name;

std::string Table::quoted_list(const std::string_view* choices, std::size_t n) {
  std::string list;
  for (std::size_t i = 0; i < n; ++i) list += (i ? ", \"" : "\"") + std::string(choices[i]) + "\"";
  return list;
}

double Table::number(std::string_view key, double def, Range r) const {
  const auto* n = static_cast<const toml::node*>(find(key));
  double v = def;
  if (n) {
    const auto num = as_number(*n);
    if (!num) fail(key, "expected a number, got " + got_instead_of_number(*n));
    v = *num;
    if (!std::isfinite(v)) fail(key, "expected a finite number, got " + format_number(v));
  }
  if (!r.contains(v)) fail(key, "value " + format_number(v) + " is out of range: must be " + r.describe());
  record(key, v);
  return v;
}

double Table::get_double(std::string_view key, double def, Range r, std::string_view doc) const {
  note(key, "number", format_number(def), r.schema_text(), doc);
  return number(key, def, r);
}

double Table::require_double(std::string_view key, Range r, std::string_view doc) const {
  note(key, "number", "required", r.schema_text(), doc);
  if (!has(key)) fail(key, "missing required key (a number " + r.describe() + ")");
  return number(key, 0.0, r);
}

std::optional<double> Table::optional_double(std::string_view key, Range r, std::string_view doc) const {
  note(key, "number", "none", r.schema_text(), doc);
  if (!has(key)) return std::nullopt;
  return number(key, 0.0, r);
}

std::int64_t Table::integer(std::string_view key, std::int64_t def, Range r) const {
  const auto* n = static_cast<const toml::node*>(find(key));
  std::int64_t v = def;
  if (n) {
    const auto* i = n->as_integer();
    if (!i) fail(key, "expected an integer, got " + got_instead_of_number(*n));
    v = i->get();
  }
  if (!r.contains(static_cast<double>(v)))
    fail(key, "value " + std::to_string(v) + " is out of range: must be " + r.describe());
  record(key, v);
  return v;
}

std::int64_t Table::get_int(std::string_view key, std::int64_t def, Range r, std::string_view doc) const {
  note(key, "integer", std::to_string(def), r.schema_text(), doc);
  return integer(key, def, r);
}

std::int64_t Table::require_int(std::string_view key, Range r, std::string_view doc) const {
  note(key, "integer", "required", r.schema_text(), doc);
  if (!has(key)) fail(key, "missing required key (an integer " + r.describe() + ")");
  return integer(key, 0, r);
}

bool Table::get_bool(std::string_view key, bool def, std::string_view doc) const {
  note(key, "bool", def ? "true" : "false", "", doc);
  const auto* n = static_cast<const toml::node*>(find(key));
  bool v = def;
  if (n) {
    const auto* b = n->as_boolean();
    if (!b) fail(key, std::string("expected a boolean (true or false), got ") + type_name(*n));
    v = b->get();
  }
  record(key, v);
  return v;
}

std::string Table::string(std::string_view key, std::string_view def) const {
  const auto* n = static_cast<const toml::node*>(find(key));
  std::string v(def);
  if (n) {
    const auto* s = n->as_string();
    if (!s) fail(key, std::string("expected a string, got ") + type_name(*n));
    v = s->get();
  }
  record(key, v);
  return v;
}

std::string Table::get_string(std::string_view key, std::string_view def, std::string_view doc) const {
  note(key, "string", quote(def), "", doc);
  return string(key, def);
}

std::string Table::require_string(std::string_view key, std::string_view doc) const {
  note(key, "string", "required", "", doc);
  if (!has(key)) fail(key, "missing required key (a string)");
  return string(key, "");
}

std::string Table::choice(std::string_view key, std::string_view def, const std::string_view* choices,
                          std::size_t count) const {
  std::string v = string(key, def);
  if (std::find(choices, choices + count, v) == choices + count)
    fail(key, "\"" + v + "\" is not one of " + quoted_list(choices, count));
  return v;
}

std::string Table::get_choice(std::string_view key, std::string_view def,
                              std::span<const std::string_view> choices, std::string_view doc) const {
  note(key, "string", quote(def), join_choices(choices.data(), choices.size()), doc);
  return choice(key, def, choices.data(), choices.size());
}

std::string Table::require_choice(std::string_view key, std::initializer_list<std::string_view> choices,
                                  std::string_view doc) const {
  note(key, "string", "required", join_choices(choices.begin(), choices.size()), doc);
  if (!has(key))
    fail(key, "missing required key (one of " + quoted_list(choices.begin(), choices.size()) + ")");
  return choice(key, "", choices.begin(), choices.size());
}

Duration Table::get_ms(std::string_view key, double def_ms, Range r, std::string_view doc) const {
  note(key, "number", format_number(def_ms), r.schema_text(), doc);
  const double ms = number(key, def_ms, r);
  if (std::abs(ms) > 9.2e12) fail(key, "value " + format_number(ms) + " ms is outside the 64-bit ns range");
  return Duration::from_ms(ms);
}

std::vector<double> Table::get_doubles(std::string_view key, std::vector<double> def, std::size_t size,
                                       Range r, std::string_view doc) const {
  std::string def_text = "[";
  for (std::size_t i = 0; i < def.size(); ++i) def_text += (i ? ", " : "") + format_number(def[i]);
  note(key, size ? "array of " + std::to_string(size) + " numbers" : "array of numbers", def_text + "]",
       r.schema_text(), doc);
  const auto* n = static_cast<const toml::node*>(find(key));
  std::vector<double> v = std::move(def);
  if (n) {
    const auto* arr = n->as_array();
    if (!arr) fail(key, std::string("expected an array of numbers, got ") + type_name(*n));
    v.clear();
    for (const auto& e : *arr) {
      const auto num = as_number(e);
      if (!num) fail(key, std::string("expected an array of numbers, found ") + type_name(e) + " in it");
      v.push_back(*num);
    }
  }
  if (size && v.size() != size)
    fail(key, "expected " + std::to_string(size) + " numbers, got " + std::to_string(v.size()));
  for (double x : v)
    if (!std::isfinite(x) || !r.contains(x))
      fail(key, "element " + format_number(x) + " is out of range: must be " + r.describe());
  record(key, v);
  return v;
}

std::filesystem::path Table::get_path(std::string_view key, std::string_view def,
                                      std::string_view doc) const {
  note(key, "path", quote(def), "", doc);
  const std::string s = string(key, def);
  if (s.empty()) return {};
  return resolve(key, s);
}

std::filesystem::path Table::require_path(std::string_view key, std::string_view doc) const {
  note(key, "path", "required", "", doc);
  if (!has(key)) fail(key, "missing required key (a file path)");
  const std::string s = string(key, "");
  if (s.empty()) return {};
  return resolve(key, s);
}

std::filesystem::path Table::resolve(std::string_view key, const std::string& written) const {
  std::filesystem::path p(written);
  // A path from the file resolves from the file's folder; one from --set from the working directory.
  const auto* n = node_ ? static_cast<const toml::table*>(node_)->get(key) : nullptr;
  if (p.is_relative() && !(n && detail::from_command_line(n->source()))) p = doc_->file_.parent_path() / p;
  return p.lexically_normal();
}

Table Table::table(std::string_view key) const {
  if (auto t = optional_table(key)) return *t;
  // An absent table reads as empty: every key takes its default.
  return Table(doc_, nullptr, full_key(key));
}

std::optional<Table> Table::optional_table(std::string_view key) const {
  const auto* n = static_cast<const toml::node*>(find(key));
  if (!n) return std::nullopt;
  if (!n->is_table()) fail(key, std::string("expected a table, got ") + type_name(*n));
  return Table(doc_, n->as_table(), full_key(key));
}

std::vector<Table> Table::tables(std::string_view key) const {
  const auto* n = static_cast<const toml::node*>(find(key));
  std::vector<Table> out;
  if (!n) return out;
  const auto* arr = n->as_array();
  if (!arr || !arr->is_array_of_tables())
    fail(key,
         std::string("expected an array of tables ([[") + std::string(key) + "]]), got " + type_name(*n));
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const auto* t = (*arr)[i].as_table();
    doc_->impl_->used.insert(t);
    out.push_back(Table(doc_, t, full_key(key) + "[" + std::to_string(i) + "]"));
  }
  return out;
}

}  // namespace mtp::config
