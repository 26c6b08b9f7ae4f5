#pragma once
// A small XML property-list parser: enough for InVesalius' main.plist (dict, array, key, string,
// integer, real, true, false, date, data as text). Written by hand because libplist is not in our
// dependency set and the subset is tiny; every malformed input is an InputError.
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace ll::io {

struct PlistValue {
  enum class Kind { String, Integer, Real, Bool, Array, Dict };
  Kind kind = Kind::String;
  std::string text;                      // String (also date/data), or the literal of Integer/Real
  double number = 0;                     // Integer, Real, Bool (0/1)
  std::vector<PlistValue> array;         // Array
  std::map<std::string, PlistValue> dict;  // Dict

  const PlistValue* find(const std::string& key) const {
    auto it = dict.find(key);
    return it == dict.end() ? nullptr : &it->second;
  }
  bool isNumber() const { return kind == Kind::Integer || kind == Kind::Real; }
};

// Parses a whole plist document; the root value (inside <plist>). Depth is limited to 64.
PlistValue parsePlist(std::string_view xml, const std::string& file);

}  // namespace ll::io
