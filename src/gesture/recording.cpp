#include "gesture/recording.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "core/error.hpp"
#include "gesture/frame_json.hpp"

namespace ll::gesture {
namespace {

using nlohmann::json;

constexpr const char* kOwnFormat = "layerlens-hand-frames";

void dropped(Recording& rec, std::size_t index, const std::string& why) {
  if (rec.malformed++ == 0) rec.firstMalformed = "frame " + std::to_string(index) + ": " + why;
}

Recording parsePlayback(const json& doc, const std::string& source) {
  Recording rec;
  rec.source = source;
  const json& meta = doc.at("metadata");
  if (!meta.is_object()) throw InputError(source, "metadata", "expected an object");
  double fv = 0;
  auto fvIt = meta.find("formatVersion");
  if (fvIt == meta.end() || !fvIt->is_number()) throw InputError(source, "metadata.formatVersion", "expected a number");
  fv = fvIt->get<double>();
  if (fv != 0.1 && fv != 1 && fv != 2)
    throw UnsupportedError(source, "metadata.formatVersion", "expected 0.1, 1 or 2, got " + fvIt->dump());
  rec.format = "leapjs-playback/" + fvIt->dump();
  if (meta.contains("title") && meta["title"].is_string()) rec.title = meta["title"].get<std::string>();
  auto fr = doc.find("frames");
  if (fr == doc.end() || !fr->is_array()) throw InputError(source, "frames", "expected an array");
  std::size_t first = 0;
  const json* tmpl = nullptr;
  if (fv == 2) {
    if (fr->empty() || !(*fr)[0].is_array()) throw InputError(source, "frames[0]", "expected the packing template");
    tmpl = &(*fr)[0];
    first = 1;
  }
  rec.frames.reserve(fr->size());
  std::string err;
  for (std::size_t i = first; i < fr->size(); ++i) {
    HandFrame f;
    try {
      if (tmpl) {
        json obj = unpackV2Frame(*tmpl, (*fr)[i]);
        if (!parseV6Frame(obj, f, err)) { dropped(rec, i, err); continue; }
      } else if (!parseV6Frame((*fr)[i], f, err)) {
        dropped(rec, i, err);
        continue;
      }
    } catch (const std::exception& e) {
      dropped(rec, i, e.what());
      continue;
    }
    rec.frames.push_back(std::move(f));
  }
  return rec;
}

Recording parseJsonLines(const std::string& text, const std::string& source) {
  Recording rec;
  rec.source = source;
  std::istringstream is(text);
  std::string line;
  std::size_t lineNo = 0;
  bool header = false;
  std::string err;
  while (std::getline(is, line)) {
    ++lineNo;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    json j = json::parse(line, nullptr, false);
    if (!header) {
      if (j.is_discarded() || !j.is_object() || j.value("format", "") != kOwnFormat)
        throw InputError(source, "line 1", std::string("expected the header {\"format\":\"") + kOwnFormat + "\",...}");
      if (j.value("version", 0) != 1) throw UnsupportedError(source, "version", "expected 1");
      rec.format = "layerlens-jsonl/1";
      rec.title = j.value("url", "");
      header = true;
      continue;
    }
    HandFrame f;
    if (j.is_discarded()) { dropped(rec, lineNo, "not valid JSON"); continue; }
    if (!parseOwnFrame(j, f, err)) { dropped(rec, lineNo, err); continue; }
    rec.frames.push_back(std::move(f));
  }
  if (!header) throw InputError(source, "", "empty recording");
  return rec;
}

}  // namespace

Recording parseRecording(const std::string& text, const std::string& source) {
  std::size_t p = text.find_first_not_of(" \t\r\n");
  if (p == std::string::npos) throw InputError(source, "", "empty file");
  // Our JSON lines start with a one-line header object; a playback file is one JSON document.
  std::size_t eol = text.find('\n', p);
  std::string firstLine = text.substr(p, eol == std::string::npos ? std::string::npos : eol - p);
  if (firstLine.find(kOwnFormat) != std::string::npos) return parseJsonLines(text, source);
  json doc = json::parse(text, nullptr, false);
  if (doc.is_discarded()) throw InputError(source, "", "expected JSON (a leapjs-playback recording or LayerLens JSON lines)");
  if (!doc.is_object() || !doc.contains("metadata"))
    throw InputError(source, "metadata", "missing: not a leapjs-playback recording");
  return parsePlayback(doc, source);
}

Recording readRecording(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "path", "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parseRecording(ss.str(), path.string());
}

void writeJsonLinesHeader(std::ostream& os, const std::string& url) {
  os << json{{"format", kOwnFormat}, {"version", 1}, {"url", url}, {"units", "mm, us"}}.dump() << '\n';
}

void writeJsonLinesFrame(std::ostream& os, const HandFrame& f) { os << frameToJson(f).dump() << '\n'; }

}  // namespace ll::gesture
