// enum_names.h: an enum's names written once, as a constexpr table of (value, name) pairs.
//
// Models: one table per enum, read by its to_string() and by the config reader's list of choices, so
// that a name is never spelt twice. A value may have more than one name (an alias, after its main
// name): name_of() gives the first. Ignores: case and whitespace (names match exactly).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>
#include <utility>

namespace mtp {

template <class E, std::size_t N>
using EnumNames = std::array<std::pair<E, std::string_view>, N>;

// The first name of `value` in `names`; "?" for a value the table lacks.
template <class E, std::size_t N>
constexpr std::string_view name_of(const EnumNames<E, N>& names, E value) {
  for (const auto& [v, n] : names)
    if (v == value) return n;
  return "?";
}

// The value named `name`, or nullopt.
template <class E, std::size_t N>
constexpr std::optional<E> value_of(const EnumNames<E, N>& names, std::string_view name) {
  for (const auto& [v, n] : names)
    if (n == name) return v;
  return std::nullopt;
}

}  // namespace mtp
