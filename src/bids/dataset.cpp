#include "bids/dataset.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>
#include <sstream>

#include "core/error.hpp"

namespace ll::bids {
namespace fs = std::filesystem;

namespace {

bool alnum(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isalnum(c) != 0; });
}

bool lowerAlnum(const std::string& s) {
  return alnum(s) && std::none_of(s.begin(), s.end(), [](unsigned char c) { return std::isupper(c) != 0; });
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep)) out.push_back(cur);
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

}  // namespace

std::string Entities::get(const std::string& key) const {
  for (const auto& [k, v] : pairs)
    if (k == key) return v;
  return "";
}

std::string Entities::prefix() const {
  std::string s;
  for (const auto& [k, v] : pairs) s += (s.empty() ? "" : "_") + k + "-" + v;
  return s;
}

std::optional<Entities> parseEntities(const std::string& fileName) {
  const auto dot = fileName.find('.');
  const std::string stem = fileName.substr(0, dot);
  Entities e;
  e.extension = dot == std::string::npos ? "" : fileName.substr(dot);
  const std::vector<std::string> parts = split(stem, '_');
  if (parts.size() < 2) return std::nullopt;
  e.suffix = parts.back();
  if (!alnum(e.suffix)) return std::nullopt;
  std::set<std::string> seen;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    const auto dash = parts[i].find('-');
    if (dash == std::string::npos) return std::nullopt;
    std::string key = parts[i].substr(0, dash), value = parts[i].substr(dash + 1);
    if (!lowerAlnum(key) || !alnum(value) || !seen.insert(key).second) return std::nullopt;
    e.pairs.emplace_back(std::move(key), std::move(value));
  }
  if (e.pairs.front().first != "sub") return std::nullopt;
  return e;
}

IgnoreRules::IgnoreRules(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;
    Rule r;
    if (line[0] == '!') {
      r.negate = true;
      line.erase(0, 1);
    }
    if (!line.empty() && line.back() == '/') {
      r.dirOnly = true;
      line.pop_back();
    }
    if (!line.empty() && line[0] == '/') {
      r.anchored = true;
      line.erase(0, 1);
    }
    if (line.find('/') != std::string::npos) r.anchored = true;
    if (line.empty()) continue;
    r.glob = line;
    rules_.push_back(std::move(r));
  }
}

IgnoreRules IgnoreRules::forDataset(const fs::path& root) {
  std::ifstream f(root / ".bidsignore", std::ios::binary);
  if (!f) return {};
  std::ostringstream ss;
  ss << f.rdbuf();
  return IgnoreRules(ss.str());
}

bool IgnoreRules::matchOne(const std::string& relPath, bool isDir) const {
  bool ignored = false;
  const std::string base = relPath.substr(relPath.rfind('/') + 1);  // npos + 1 == 0
  for (const Rule& r : rules_) {
    if (r.dirOnly && !isDir) continue;
    bool hit;
    if (r.anchored) {
      // "**" crosses folders: then '*' may match '/', as gitignore's "a/**/b" does.
      const int flags = r.glob.find("**") != std::string::npos ? 0 : FNM_PATHNAME;
      hit = fnmatch(r.glob.c_str(), relPath.c_str(), flags) == 0;
    } else {
      hit = fnmatch(r.glob.c_str(), base.c_str(), 0) == 0;
    }
    if (hit) ignored = !r.negate;
  }
  return ignored;
}

bool IgnoreRules::ignored(const std::string& relPath, bool isDir) const {
  if (rules_.empty()) return false;
  // Every folder above the path first: an ignored folder hides all below it.
  for (std::size_t slash = relPath.find('/'); slash != std::string::npos;
       slash = relPath.find('/', slash + 1))
    if (matchOne(relPath.substr(0, slash), true)) return true;
  return matchOne(relPath, isDir);
}

std::string stripPrefix(const std::string& label, const std::string& key) {
  const std::string p = key + "-";
  return label.rfind(p, 0) == 0 ? label.substr(p.size()) : label;
}

namespace {

// The sorted entries of a folder (sorted so that runs and reports are in a stable order).
std::vector<fs::directory_entry> entries(const fs::path& dir) {
  std::vector<fs::directory_entry> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) out.push_back(*it);
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.path() < b.path(); });
  return out;
}

bool isT1wImage(const Entities& e) {
  return e.suffix == "T1w" && (e.extension == ".nii" || e.extension == ".nii.gz");
}

}  // namespace

std::vector<T1wScan> findT1wScans(const fs::path& root, const DiscoveryOptions& o) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) throw InputError(root.string(), "", "expected a BIDS dataset folder");
  if (!fs::is_regular_file(root / "dataset_description.json", ec))
    throw InputError(
        root.string(), "dataset_description.json",
        "missing: expected a BIDS dataset (a folder with dataset_description.json and sub-*/ folders)");
  const IgnoreRules ignore = IgnoreRules::forDataset(root);
  std::set<std::string> wantSub, wantSes;
  for (const auto& p : o.participants) wantSub.insert(stripPrefix(p, "sub"));
  for (const auto& s : o.sessions) wantSes.insert(stripPrefix(s, "ses"));

  std::vector<T1wScan> scans;
  auto scanAnat = [&](const fs::path& anat, const std::string& rel, const std::string& sub,
                      const std::string& ses) {
    for (const auto& f : entries(anat)) {
      const std::string name = f.path().filename().string();
      const std::string relFile = rel + "/" + name;
      if (!f.is_regular_file(ec) || ignore.ignored(relFile, false)) continue;
      const std::optional<Entities> e = parseEntities(name);
      if (!e || !isT1wImage(*e)) continue;
      if (e->get("sub") != sub || e->get("ses") != ses)
        throw InputError(f.path().string(), "entities",
                         "expected sub-" + sub + (ses.empty() ? "" : "_ses-" + ses) + " as in its folders");
      scans.push_back({f.path(), relFile, *e});
    }
  };
  for (const auto& s : entries(root)) {
    const std::string subDir = s.path().filename().string();
    if (!s.is_directory(ec) || subDir.rfind("sub-", 0) != 0 || ignore.ignored(subDir, true)) continue;
    const std::string sub = subDir.substr(4);
    if (!wantSub.empty() && !wantSub.count(sub)) continue;
    if (wantSes.empty() && fs::is_directory(s.path() / "anat", ec) && !ignore.ignored(subDir + "/anat", true))
      scanAnat(s.path() / "anat", subDir + "/anat", sub, "");
    for (const auto& d : entries(s.path())) {
      const std::string sesDir = d.path().filename().string();
      const std::string relSes = subDir + "/" + sesDir;
      if (!d.is_directory(ec) || sesDir.rfind("ses-", 0) != 0 || ignore.ignored(relSes, true)) continue;
      const std::string ses = sesDir.substr(4);
      if (!wantSes.empty() && !wantSes.count(ses)) continue;
      if (fs::is_directory(d.path() / "anat", ec) && !ignore.ignored(relSes + "/anat", true))
        scanAnat(d.path() / "anat", relSes + "/anat", sub, ses);
    }
  }
  std::sort(scans.begin(), scans.end(),
            [](const T1wScan& a, const T1wScan& b) { return a.relPath < b.relPath; });
  for (const std::string& sub : wantSub)
    if (std::none_of(scans.begin(), scans.end(), [&](const T1wScan& t) { return t.subject() == sub; }))
      throw InputError(root.string(), "--participant-label",
                       "no T1w scan for sub-" + sub + (wantSes.empty() ? "" : " in the sessions asked for"));
  for (const std::string& ses : wantSes)
    if (std::none_of(scans.begin(), scans.end(), [&](const T1wScan& t) { return t.session() == ses; }))
      throw InputError(root.string(), "--session-label", "no T1w scan in ses-" + ses);
  if (scans.empty())
    throw InputError(root.string(), "",
                     "no T1w scans (sub-*/[ses-*/]anat/*_T1w.nii[.gz]) outside .bidsignore");
  return scans;
}

std::vector<std::string> participantLabels(const std::vector<T1wScan>& scans) {
  std::set<std::string> s;
  for (const auto& t : scans) s.insert(t.subject());
  return {s.begin(), s.end()};
}

}  // namespace ll::bids
