#include "io/plist.hpp"

#include <cmath>
#include <cstdlib>

#include "core/error.hpp"

namespace ll::io {

namespace {

class Parser {
 public:
  Parser(std::string_view s, const std::string& file) : s_(s), file_(file) {}

  PlistValue document() {
    skipMisc();
    if (!startsWith("<plist")) fail("expected a <plist> root element");
    skipPast('>');
    skipMisc();
    PlistValue v = value(0);
    skipMisc();
    expectTag("/plist");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(file_, "plist", what + " (at byte " + std::to_string(p_) + ")");
  }
  bool startsWith(std::string_view t) const { return s_.substr(p_, t.size()) == t; }
  void skipWs() {
    while (p_ < s_.size() && (s_[p_] == ' ' || s_[p_] == '\t' || s_[p_] == '\n' || s_[p_] == '\r')) ++p_;
  }
  void skipPast(char c) {
    while (p_ < s_.size() && s_[p_] != c) ++p_;
    if (p_ >= s_.size()) fail(std::string("expected '") + c + "'");
    ++p_;
  }
  // Whitespace, <?xml ...?>, <!DOCTYPE ...>, <!-- ... -->.
  void skipMisc() {
    for (;;) {
      skipWs();
      if (startsWith("<?")) {
        auto e = s_.find("?>", p_);
        if (e == std::string_view::npos) fail("unterminated <? ... ?>");
        p_ = e + 2;
      } else if (startsWith("<!--")) {
        auto e = s_.find("-->", p_);
        if (e == std::string_view::npos) fail("unterminated comment");
        p_ = e + 3;
      } else if (startsWith("<!")) {
        skipPast('>');
      } else {
        return;
      }
    }
  }
  // Reads "<name>" or "<name/>"; returns the name, sets selfClosing.
  std::string tag(bool& selfClosing) {
    skipMisc();
    if (p_ >= s_.size() || s_[p_] != '<') fail("expected an element");
    ++p_;
    const std::size_t b = p_;
    if (p_ < s_.size() && s_[p_] == '/') ++p_;  // a closing tag keeps its '/' in the name
    while (p_ < s_.size() && s_[p_] != '>' && s_[p_] != '/' && s_[p_] != ' ' && s_[p_] != '\t' && s_[p_] != '\n' &&
           s_[p_] != '\r')
      ++p_;
    std::string name(s_.substr(b, p_ - b));
    while (p_ < s_.size() && s_[p_] != '>') ++p_;
    if (p_ >= s_.size()) fail("unterminated element <" + name);
    selfClosing = s_[p_ - 1] == '/';
    ++p_;
    return name;
  }
  void expectTag(const std::string& name) {
    bool sc = false;
    std::string t = tag(sc);
    if (t != name) fail("expected <" + name + ">, got <" + t + ">");
  }
  std::string textUntil(const std::string& closing) {
    auto e = s_.find("</" + closing, p_);
    if (e == std::string_view::npos) fail("expected </" + closing + ">");
    std::string raw(s_.substr(p_, e - p_));
    p_ = e;
    expectTag("/" + closing);
    return unescape(raw);
  }
  static std::string unescape(const std::string& r) {
    std::string o;
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (r[i] != '&') { o += r[i]; continue; }
      auto e = r.find(';', i);
      if (e == std::string::npos) { o += r[i]; continue; }
      std::string ent = r.substr(i + 1, e - i - 1);
      if (ent == "lt") o += '<';
      else if (ent == "gt") o += '>';
      else if (ent == "amp") o += '&';
      else if (ent == "quot") o += '"';
      else if (ent == "apos") o += '\'';
      else { o += r.substr(i, e - i + 1); }
      i = e;
    }
    return o;
  }
  double parseNumber(const std::string& t, bool integer) {
    const char* b = t.c_str();
    char* end = nullptr;
    double v = integer ? double(std::strtoll(b, &end, 10)) : std::strtod(b, &end);
    while (end && (*end == ' ' || *end == '\n' || *end == '\t' || *end == '\r')) ++end;
    if (end == b || (end && *end != '\0')) fail(std::string("expected a number in <") + (integer ? "integer" : "real") + ">, got \"" + t + "\"");
    return v;
  }
  PlistValue value(int depth) {
    if (depth > 64) fail("nesting deeper than 64");
    bool sc = false;
    const std::string t = tag(sc);
    PlistValue v;
    if (t == "dict") {
      v.kind = PlistValue::Kind::Dict;
      if (sc) return v;
      for (;;) {
        bool ksc = false;
        const std::size_t save = p_;
        std::string k = tag(ksc);
        if (k == "/dict") break;
        if (k != "key" || ksc) { p_ = save; fail("expected <key> in <dict>, got <" + k + ">"); }
        std::string key = textUntil("key");
        v.dict[key] = value(depth + 1);
      }
    } else if (t == "array") {
      v.kind = PlistValue::Kind::Array;
      if (sc) return v;
      for (;;) {
        skipMisc();
        if (startsWith("</array")) { expectTag("/array"); break; }
        if (p_ >= s_.size()) fail("unterminated <array>");
        v.array.push_back(value(depth + 1));
      }
    } else if (t == "string" || t == "date" || t == "data") {
      v.kind = PlistValue::Kind::String;
      if (!sc) v.text = textUntil(t);
    } else if (t == "integer" || t == "real") {
      v.kind = t == "integer" ? PlistValue::Kind::Integer : PlistValue::Kind::Real;
      if (sc) fail("expected a value in <" + t + ">");
      v.text = textUntil(t);
      v.number = parseNumber(v.text, t == "integer");
    } else if (t == "true" || t == "false") {
      v.kind = PlistValue::Kind::Bool;
      v.number = t == "true" ? 1 : 0;
      if (!sc) expectTag("/" + t);
    } else {
      fail("expected a plist value element, got <" + t + ">");
    }
    return v;
  }

  std::string_view s_;
  std::string file_;
  std::size_t p_ = 0;
};

}  // namespace

PlistValue parsePlist(std::string_view xml, const std::string& file) { return Parser(xml, file).document(); }

}  // namespace ll::io
