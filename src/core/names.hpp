#pragma once
// Name tables for enums: the spelling users type on the command line and in the viewer, kept
// beside each enum as a constexpr array of {name, value}, so the parser, the error message and
// the --help text all come from one list.
//
//   inline constexpr NameEntry<Shading> kShadingNames[] = {{"on", Shading::On}, {"off", Shading::Off}};
//   Shading s = parseName(kShadingNames, text, "--shading");   // InputError listing on|off
//   choiceList(kShadingNames)                                  // "on|off"
// Later entries with a value already listed are aliases: accepted, left out of choiceList().
#include <cstddef>
#include <string>
#include <string_view>

#include "core/error.hpp"

namespace ll {

template <class E>
struct NameEntry {
  const char* name;
  E value;
};

// "a|b|c": the first name of every value, in table order.
template <class E, std::size_t N>
std::string choiceList(const NameEntry<E> (&table)[N]) {
  std::string s;
  for (std::size_t i = 0; i < N; ++i) {
    bool alias = false;
    for (std::size_t j = 0; j < i; ++j) alias = alias || table[j].value == table[i].value;
    if (alias) continue;
    if (!s.empty()) s += '|';
    s += table[i].name;
  }
  return s;
}

// True and `out` set when `text` is a name of the table.
template <class E, std::size_t N>
bool lookupName(const NameEntry<E> (&table)[N], std::string_view text, E& out) {
  for (const auto& e : table)
    if (text == e.name) {
      out = e.value;
      return true;
    }
  return false;
}

// The value named `text`; ll::InputError("", field, "expected a|b|c, got 'text'") otherwise.
template <class E, std::size_t N>
E parseName(const NameEntry<E> (&table)[N], std::string_view text, const std::string& field) {
  E v{};
  if (!lookupName(table, text, v))
    throw InputError("", field, "expected " + choiceList(table) + ", got '" + std::string(text) + "'");
  return v;
}

// The first name of `value` ("?" when the table lacks it).
template <class E, std::size_t N>
const char* nameOf(const NameEntry<E> (&table)[N], E value) {
  for (const auto& e : table)
    if (e.value == value) return e.name;
  return "?";
}

}  // namespace ll
