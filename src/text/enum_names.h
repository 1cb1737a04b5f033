#pragma once
// One name table per enum (internal): the words of an enum's values, the first word of each
// value its canonical name, later ones accepted aliases. Every ToString / ...FromString of the
// library goes through it, so that every unknown word gets the same message,
// "unknown <what> '<word>' (valid: a, b, c)", and every name is written once.

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

#include "text/printable.h"

namespace holdfast::text {

template <class E>
struct EnumName {
  E value;
  std::string_view name;
};

/// The canonical (first) name of `value` in `table`; "?" for a value the table lacks.
template <class E, std::size_t N>
constexpr std::string_view NameOf(const std::array<EnumName<E>, N>& table, E value) {
  for (const auto& entry : table) {
    if (entry.value == value) {
      return entry.name;
    }
  }
  return "?";
}

/// Every name of `table`, in order, separated by ", ".
template <class E, std::size_t N>
std::string NameList(const std::array<EnumName<E>, N>& table) {
  std::string out;
  for (const auto& entry : table) {
    if (!out.empty()) {
      out += ", ";
    }
    out += entry.name;
  }
  return out;
}

/// The value named `name`; throws std::invalid_argument "unknown <what> '<name>' (valid: ...)",
/// the name made printable (Printable).
template <class E, std::size_t N>
E ValueOf(const std::array<EnumName<E>, N>& table, std::string_view name, std::string_view what) {
  for (const auto& entry : table) {
    if (entry.name == name) {
      return entry.value;
    }
  }
  throw std::invalid_argument("unknown " + std::string(what) + " '" + Printable(name) +
                              "' (valid: " + NameList(table) + ")");
}

}  // namespace holdfast::text
