#include "markdown_links.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

namespace fs = std::filesystem;

namespace ll::test::docs {
namespace {

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  std::istringstream in(text);
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

// Leading spaces of a line (tabs count as 4, as in CommonMark).
int indentOf(const std::string& s) {
  int n = 0;
  for (char c : s) {
    if (c == ' ')
      ++n;
    else if (c == '\t')
      n += 4;
    else
      break;
  }
  return n;
}

// Punctuation and symbols outside ASCII that GitHub drops from anchors (its slugger keeps letters,
// marks, numbers, connector punctuation, spaces and hyphens). The blocks these docs can contain.
bool droppedFromSlug(char32_t c) {
  if (c >= 0xA1 && c <= 0xBF) {
    return !(c == 0xAA || c == 0xB2 || c == 0xB3 || c == 0xB5 || c == 0xB9 || c == 0xBA || c == 0xBC ||
             c == 0xBD || c == 0xBE);
  }
  if (c == 0xD7 || c == 0xF7) return true;
  return (c >= 0x2010 && c <= 0x2027) || (c >= 0x2030 && c <= 0x205E) || (c >= 0x20A0 && c <= 0x20CF) ||
         (c >= 0x2190 && c <= 0x23FF) || (c >= 0x2500 && c <= 0x27BF) || (c >= 0x2900 && c <= 0x2BFF) ||
         (c >= 0x3000 && c <= 0x303F) || (c >= 0x1F000 && c <= 0x1FAFF);
}

std::string percentDecode(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

// The target of an inline link whose "](" ends just before `pos`: up to the closing parenthesis
// (balanced), without a title.
std::string inlineTarget(const std::string& line, size_t pos) {
  while (pos < line.size() && line[pos] == ' ') ++pos;
  if (pos < line.size() && line[pos] == '<') {
    const auto e = line.find('>', pos);
    return e == std::string::npos ? line.substr(pos + 1) : line.substr(pos + 1, e - pos - 1);
  }
  std::string t;
  int depth = 0;
  for (; pos < line.size(); ++pos) {
    const char c = line[pos];
    if (c == ' ' || c == '\t') break;
    if (c == '(') ++depth;
    if (c == ')' && depth-- == 0) break;
    t += c;
  }
  return t;
}

// Replaces inline code spans by spaces and hands their contents to `code`.
std::string stripCodeSpans(const std::string& line, int lineNo, std::vector<CodeRef>& code) {
  std::string out;
  size_t i = 0;
  while (i < line.size()) {
    if (line[i] != '`') {
      out += line[i++];
      continue;
    }
    size_t run = 0;
    while (i + run < line.size() && line[i + run] == '`') ++run;
    // Find a closing run of exactly the same length.
    size_t j = i + run, close = std::string::npos;
    while (j < line.size()) {
      if (line[j] != '`') {
        ++j;
        continue;
      }
      size_t r = 0;
      while (j + r < line.size() && line[j + r] == '`') ++r;
      if (r == run) {
        close = j;
        break;
      }
      j += r;
    }
    if (close == std::string::npos) {  // a lone backtick run is text
      out.append(run, '`');
      i += run;
      continue;
    }
    code.push_back({trim(line.substr(i + run, close - i - run)), lineNo});
    out.append(close + run - i, ' ');
    i = close + run;
  }
  return out;
}

void addAnchor(MarkdownFile& md, std::map<std::string, int>& seen, const std::string& heading) {
  const std::string slug = githubSlug(heading);
  const int n = seen[slug]++;
  md.anchors.insert(n == 0 ? slug : slug + "-" + std::to_string(n));
}

}  // namespace

std::string githubSlug(const std::string& heading) {
  static const std::regex image(R"(!\[([^\]]*)\]\([^)]*\))"), link(R"(\[([^\]]*)\]\([^)]*\))"),
      tag(R"(<[^>]+>)");
  std::string text = std::regex_replace(heading, image, "$1");
  text = std::regex_replace(text, link, "$1");
  text = std::regex_replace(text, tag, "");
  text = trim(text);
  std::string slug;
  for (size_t i = 0; i < text.size();) {
    const auto b = static_cast<unsigned char>(text[i]);
    if (b < 0x80) {
      if (std::isalnum(b) || b == '-' || b == '_')
        slug += static_cast<char>(std::tolower(b));
      else if (b == ' ')
        slug += '-';
      ++i;
      continue;
    }
    // Decode one UTF-8 sequence.
    const size_t len = b >= 0xF0 ? 4 : b >= 0xE0 ? 3 : b >= 0xC0 ? 2 : 1;
    char32_t c = len == 4 ? (b & 0x07) : len == 3 ? (b & 0x0F) : len == 2 ? (b & 0x1F) : b;
    for (size_t k = 1; k < len && i + k < text.size(); ++k)
      c = (c << 6) | (static_cast<unsigned char>(text[i + k]) & 0x3F);
    if (!droppedFromSlug(c)) {
      if (c >= 0xC0 && c <= 0xDE && c != 0xD7) {  // Latin-1 capitals: lower case, as GitHub does
        c += 0x20;
        slug += static_cast<char>(0xC0 | (c >> 6));
        slug += static_cast<char>(0x80 | (c & 0x3F));
      } else {
        slug += text.substr(i, len);
      }
    }
    i += len;
  }
  return slug;
}

MarkdownFile parseMarkdown(const std::string& text) {
  static const std::regex atx(R"(^ {0,3}(#{1,6})(?:[ \t]+(.*?))?[ \t]*$)"), closing(R"([ \t]+#+$)"),
      setext(R"(^ {0,3}(=+|-+)[ \t]*$)"), refDef(R"(^ {0,3}\[[^\]]+\]:[ \t]*<?([^ \t>]+)>?)"),
      htmlLink(R"((?:src|href)[ \t]*=[ \t]*["']([^"']*)["'])", std::regex::icase),
      htmlId(R"(<[^>]*\s(?:id|name)[ \t]*=[ \t]*["']([^"']+)["'])", std::regex::icase);
  MarkdownFile md;
  std::map<std::string, int> seen;
  bool inFence = false;
  char fenceChar = 0;
  size_t fenceLen = 0;
  std::string paragraph;  // the previous line when it can be a setext heading's text
  const auto lines = splitLines(text);
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string& raw = lines[i];
    const int lineNo = static_cast<int>(i) + 1;
    const std::string t = trim(raw);
    if (t.rfind("```", 0) == 0 || t.rfind("~~~", 0) == 0) {  // fences may be indented in lists
      const size_t run =
          t.find_first_not_of(t[0]) == std::string::npos ? t.size() : t.find_first_not_of(t[0]);
      if (!inFence) {
        inFence = true;
        fenceChar = t[0];
        fenceLen = run;
        paragraph.clear();
        continue;
      }
      if (t[0] == fenceChar && run >= fenceLen && trim(t.substr(run)).empty()) {
        inFence = false;
        continue;
      }
    }
    if (inFence) {
      md.code.push_back({raw, lineNo});
      continue;
    }
    const std::string line = stripCodeSpans(raw, lineNo, md.code);
    std::smatch m;
    bool heading = false;
    if (std::regex_match(raw, m, atx)) {
      addAnchor(md, seen, std::regex_replace(m[2].str(), closing, ""));
      heading = true;
    } else if (!paragraph.empty() && std::regex_match(raw, setext)) {
      addAnchor(md, seen, paragraph);
      heading = true;
    }
    for (size_t p = line.find("]("); p != std::string::npos; p = line.find("](", p + 2))
      md.links.push_back({inlineTarget(line, p + 2), lineNo});
    if (std::regex_search(line, m, refDef)) md.links.push_back({m[1].str(), lineNo});
    for (auto it = std::sregex_iterator(line.begin(), line.end(), htmlLink); it != std::sregex_iterator();
         ++it)
      md.links.push_back({(*it)[1].str(), lineNo});
    for (auto it = std::sregex_iterator(line.begin(), line.end(), htmlId); it != std::sregex_iterator(); ++it)
      md.anchors.insert((*it)[1].str());
    // A setext underline only follows plain paragraph text (not a list item, table row, quote).
    const bool plain = !heading && !t.empty() && indentOf(raw) <= 3 && t[0] != '|' && t[0] != '>' &&
                       t[0] != '<' && t.rfind("- ", 0) != 0 && t.rfind("* ", 0) != 0 &&
                       t.rfind("+ ", 0) != 0 && !std::isdigit(static_cast<unsigned char>(t[0]));
    paragraph = plain ? t : std::string();
  }
  return md;
}

std::vector<std::string> markdownFiles(const fs::path& root) {
  std::vector<std::string> files;
  if (fs::exists(root / "README.md")) files.push_back("README.md");
  if (fs::is_directory(root / "docs")) {
    for (const auto& e : fs::recursive_directory_iterator(root / "docs"))
      if (e.is_regular_file() && e.path().extension() == ".md")
        files.push_back(e.path().lexically_relative(root).generic_string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::string> brokenLinks(const fs::path& root, const std::vector<std::string>& files) {
  static const std::regex scheme(R"(^[A-Za-z][A-Za-z0-9+.-]*:)");
  const fs::path top = fs::weakly_canonical(root);
  std::map<fs::path, MarkdownFile> parsed;
  auto parse = [&](const fs::path& p) -> const MarkdownFile& {
    auto it = parsed.find(p);
    if (it == parsed.end()) it = parsed.emplace(p, parseMarkdown(readText(p))).first;
    return it->second;
  };
  std::vector<std::string> broken;
  for (const auto& file : files) {
    const fs::path self = fs::weakly_canonical(top / file);
    for (const auto& link : parse(self).links) {
      const std::string where = file + ":" + std::to_string(link.line) + ": " + link.target + ": ";
      if (link.target.empty()) {
        broken.push_back(where + "empty link target");
        continue;
      }
      if (std::regex_search(link.target, scheme) || link.target.rfind("//", 0) == 0) continue;  // external
      const auto hash = link.target.find('#');
      const std::string path = percentDecode(link.target.substr(0, hash));
      const std::string anchor =
          hash == std::string::npos ? std::string() : percentDecode(link.target.substr(hash + 1));
      fs::path target = self;
      if (!path.empty()) {
        target = fs::weakly_canonical(path[0] == '/' ? top / path.substr(1) : self.parent_path() / path);
        const fs::path rel = target.lexically_relative(top);
        if (rel.empty() || *rel.begin() == "..") {
          broken.push_back(where + "leaves the repository");
          continue;
        }
        if (!fs::exists(target)) {
          broken.push_back(where + "no such file");
          continue;
        }
      }
      if (!anchor.empty() && fs::is_regular_file(target) && target.extension() == ".md" &&
          !parse(target).anchors.count(anchor))
        broken.push_back(where + "no heading with that anchor in " +
                         target.lexically_relative(top).generic_string());
    }
  }
  return broken;
}

std::vector<QuotedCommand> quotedCommands(const MarkdownFile& md) {
  std::vector<QuotedCommand> out;
  for (const auto& c : md.code) {
    std::istringstream in(c.text);
    std::vector<std::string> words;
    for (std::string w; in >> w;) words.push_back(w);
    for (size_t i = 0; i < words.size(); ++i) {
      const std::string& w = words[i];
      const auto slash = w.rfind('/');
      if ((slash == std::string::npos ? w : w.substr(slash + 1)) != "layerlens") continue;
      QuotedCommand q{{}, c.line};
      for (size_t k = i + 1; k < words.size(); ++k) {
        std::string a = words[k];
        if (a == "|" || a == "||" || a == "&&" || a == ";" || a[0] == '#' || a[0] == '>' ||
            a.rfind("2>", 0) == 0)
          break;
        if (a == "\\") continue;
        const bool last = a.back() == ';';
        if (last) a.pop_back();
        if (!a.empty()) q.words.push_back(a);
        if (last) break;
      }
      out.push_back(std::move(q));
    }
  }
  return out;
}

}  // namespace ll::test::docs
