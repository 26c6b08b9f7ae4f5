#include "scene/parse.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

#include "core/error.hpp"

namespace ll::scene {

namespace {

// One whole item as a finite double (from_chars: no locale, no leading '+' or spaces accepted).
bool toDouble(const std::string& item, double& out) {
  const char* b = item.data();
  const char* e = b + item.size();
  if (b != e && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, e, out);
  return ec == std::errc() && p == e && b != e && std::isfinite(out);
}

bool toInt(const std::string& item, int& out) {
  const char* b = item.data();
  const char* e = b + item.size();
  auto [p, ec] = std::from_chars(b, e, out);
  return ec == std::errc() && p == e && b != e;
}

}  // namespace

std::vector<double> parseNumberList(const std::string& text, const std::string& field, const std::string& expect,
                                    std::size_t minCount, std::size_t maxCount) {
  auto fail = [&] { return InputError("", field, "expected " + expect + ", got '" + text + "'"); };
  std::vector<double> v;
  std::size_t start = 0;
  while (true) {
    std::size_t comma = text.find(',', start);
    std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    double x = 0;
    if (!toDouble(item, x)) throw fail();
    v.push_back(x);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (v.size() < minCount || v.size() > maxCount) throw fail();
  return v;
}

Size2 parseSize(const std::string& text, const std::string& field, int minSide, int maxSide) {
  Size2 s;
  const std::size_t x = text.find_first_of("xX");
  bool ok;
  if (x == std::string::npos) {
    ok = toInt(text, s.width);
    s.height = s.width;
  } else {
    ok = toInt(text.substr(0, x), s.width) && toInt(text.substr(x + 1), s.height);
  }
  if (!ok || s.width < minSide || s.height < minSide || s.width > maxSide || s.height > maxSide)
    throw InputError("", field,
                     "expected WxH (or N for NxN) with " + std::to_string(minSide) + ".." + std::to_string(maxSide) +
                         " pixels each, got '" + text + "'");
  return s;
}

}  // namespace ll::scene
