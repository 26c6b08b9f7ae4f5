#include "transfer/tf_io.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/install_paths.hpp"

namespace ll {

using nlohmann::json;

namespace {

const char* modeName(TfMode m) { return nameOf(kTfModeNames, m); }
const char* unitsName(TfUnits u) { return nameOf(kTfUnitsNames, u); }
const char* rampName(RampShape r) { return nameOf(kRampShapeNames, r); }

// The value a table names; InputError `expected "a", "b" or "c", got "s"` otherwise (JSON's quotes).
template <class E, std::size_t N>
E parseJsonName(const NameEntry<E> (&table)[N], const std::string& s, const std::string& file, const std::string& field) {
  E v{};
  if (lookupName(table, s, v)) return v;
  const std::string list = choiceList(table);
  std::string quoted;
  std::size_t start = 0;
  for (std::size_t bar; (bar = list.find('|', start)) != std::string::npos; start = bar + 1)
    quoted += (quoted.empty() ? "\"" : ", \"") + list.substr(start, bar - start) + "\"";
  quoted += (quoted.empty() ? "\"" : " or \"") + list.substr(start) + "\"";
  throw InputError(file, field, "expected " + quoted + ", got \"" + s + "\"");
}

std::string typeName(const json& j) { return j.type_name(); }

// Shortest decimal that reads back as the same float (0.05f is written "0.05", not 0.0500000007).
double tidy(float f) {
  char buf[32];
  for (int prec = 6; prec <= 9; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, double(f));
    double d = std::strtod(buf, nullptr);
    if (float(d) == f) return d;
  }
  return double(f);
}

void requireKeys(const json& obj, const std::set<std::string>& allowed, const std::string& file,
                 const std::string& prefix) {
  for (auto it = obj.begin(); it != obj.end(); ++it)
    if (!allowed.count(it.key())) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw InputError(file, prefix + it.key(), "unknown key (expected one of: " + list + ")");
    }
}

float getNumber(const json& j, const std::string& file, const std::string& field) {
  if (!j.is_number()) throw InputError(file, field, "expected a number, got " + typeName(j));
  double v = j.get<double>();
  if (!std::isfinite(v)) throw InputError(file, field, "expected a finite number");
  return float(v);
}

std::string getString(const json& j, const std::string& file, const std::string& field) {
  if (!j.is_string()) throw InputError(file, field, "expected a string, got " + typeName(j));
  return j.get<std::string>();
}

RampShape parseRamp(const std::string& s, const std::string& file, const std::string& field) {
  return parseJsonName(kRampShapeNames, s, file, field);
}

TransferFunction fromLayerLensJson(const json& root, const std::string& file) {
  requireKeys(root, {"name", "description", "mode", "units", "ramp", "opacityUnitVoxels", "bands", "format"}, file, "");
  TransferFunction tf;
  if (root.contains("format")) {
    std::string f = getString(root["format"], file, "format");
    if (f != "layerlens-tf-1") throw InputError(file, "format", "expected \"layerlens-tf-1\", got \"" + f + "\"");
  }
  if (root.contains("name")) tf.name = getString(root["name"], file, "name");
  if (root.contains("description")) tf.description = getString(root["description"], file, "description");
  if (root.contains("mode")) tf.mode = parseJsonName(kTfModeNames, getString(root["mode"], file, "mode"), file, "mode");
  if (root.contains("units")) {
    tf.units = parseJsonName(kTfUnitsNames, getString(root["units"], file, "units"), file, "units");
  }
  RampShape defaultRamp = RampShape::Smooth;
  if (root.contains("ramp")) defaultRamp = parseRamp(getString(root["ramp"], file, "ramp"), file, "ramp");
  if (root.contains("opacityUnitVoxels"))
    tf.opacityUnitVoxels = getNumber(root["opacityUnitVoxels"], file, "opacityUnitVoxels");
  if (!root.contains("bands")) throw InputError(file, "bands", "missing (expected an array of bands)");
  const json& bands = root["bands"];
  if (!bands.is_array()) throw InputError(file, "bands", "expected an array, got " + typeName(bands));
  if (bands.empty()) throw InputError(file, "bands", "expected at least one band");
  for (std::size_t i = 0; i < bands.size(); ++i) {
    const std::string p = "bands[" + std::to_string(i) + "]";
    const json& jb = bands[i];
    if (!jb.is_object()) throw InputError(file, p, "expected an object, got " + typeName(jb));
    requireKeys(jb, {"name", "b0", "b1", "b2", "b3", "color", "opacity", "ramp"}, file, p + ".");
    Band band;
    for (const char* k : {"name", "b0", "b1", "b2", "b3", "color", "opacity"})
      if (!jb.contains(k)) throw InputError(file, p + "." + k, "missing");
    band.name = getString(jb["name"], file, p + ".name");
    Trapezoid& t = band.shape;
    t.b0 = getNumber(jb["b0"], file, p + ".b0");
    t.b1 = getNumber(jb["b1"], file, p + ".b1");
    t.b2 = getNumber(jb["b2"], file, p + ".b2");
    t.b3 = getNumber(jb["b3"], file, p + ".b3");
    const json& c = jb["color"];
    if (!c.is_array() || c.size() != 3)
      throw InputError(file, p + ".color", "expected an array of 3 numbers [r, g, b] in [0, 1]");
    t.r = getNumber(c[0], file, p + ".color[0]");
    t.g = getNumber(c[1], file, p + ".color[1]");
    t.b = getNumber(c[2], file, p + ".color[2]");
    t.opacity = getNumber(jb["opacity"], file, p + ".opacity");
    t.ramp = jb.contains("ramp") ? parseRamp(getString(jb["ramp"], file, p + ".ramp"), file, p + ".ramp") : defaultRamp;
    tf.bands.push_back(std::move(band));
  }
  validateTransferFunction(tf, file);
  return tf;
}

Band vtkBand(const std::vector<double>& v, std::size_t index, const std::string& file, const std::string& field) {
  if (v.size() != 8)
    throw InputError(file, field, "expected 8 numbers (b0 b1 b2 b3 R G B A), got " + std::to_string(v.size()));
  Band b;
  b.name = "trapezoid" + std::to_string(index);
  b.shape = Trapezoid{float(v[0]), float(v[1]), float(v[2]), float(v[3]),
                      float(v[4]), float(v[5]), float(v[6]), float(v[7])};
  return b;
}

// The VTK harness's JSON: {"ramp": "linear", "combine": "sum", "trapezoids": [[8 numbers], ...]}.
TransferFunction fromVtkJson(const json& root, const std::string& file) {
  requireKeys(root, {"ramp", "combine", "trapezoids"}, file, "");
  TransferFunction tf;
  tf.name = std::filesystem::path(file).stem().string();
  tf.description = "VTK baseline harness transfer function";
  RampShape ramp = RampShape::Linear;  // vtk_bench's default
  if (root.contains("ramp")) ramp = parseRamp(getString(root["ramp"], file, "ramp"), file, "ramp");
  if (root.contains("combine")) {
    std::string c = getString(root["combine"], file, "combine");
    if (c != "sum" && c != "max") throw InputError(file, "combine", "expected \"sum\" or \"max\", got \"" + c + "\"");
    tf.mode = c == "max" ? TfMode::Max : TfMode::Overlapping;
  }
  const json& traps = root["trapezoids"];
  if (!traps.is_array() || traps.empty())
    throw InputError(file, "trapezoids", "expected a non-empty array of [b0,b1,b2,b3,r,g,b,a]");
  for (std::size_t i = 0; i < traps.size(); ++i) {
    const std::string p = "trapezoids[" + std::to_string(i) + "]";
    if (!traps[i].is_array()) throw InputError(file, p, "expected an array of 8 numbers, got " + typeName(traps[i]));
    std::vector<double> v;
    for (std::size_t k = 0; k < traps[i].size(); ++k) v.push_back(getNumber(traps[i][k], file, p + "[" + std::to_string(k) + "]"));
    Band b = vtkBand(v, i, file, p);
    b.shape.ramp = ramp;
    tf.bands.push_back(b);
  }
  validateTransferFunction(tf, file);
  return tf;
}

// The VTK harness's text: 8 numbers a line, '#' comments, "ramp smooth|linear", "combine sum|max".
TransferFunction fromVtkText(const std::string& text, const std::string& file) {
  TransferFunction tf;
  tf.name = std::filesystem::path(file).stem().string();
  tf.description = "VTK baseline harness transfer function";
  RampShape ramp = RampShape::Linear;  // vtk_bench's default when the file says nothing
  std::istringstream in(text);
  std::string line;
  int ln = 0;
  while (std::getline(in, line)) {
    ++ln;
    const std::string field = "line " + std::to_string(ln);
    if (auto h = line.find('#'); h != std::string::npos) line.resize(h);
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream w(line);
    std::string first;
    if (!(w >> first)) continue;
    if (first == "ramp" || first == "combine") {
      std::string v, extra;
      w >> v;
      if (w >> extra) throw InputError(file, field, "expected one word after '" + first + "'");
      if (first == "ramp") ramp = parseRamp(v, file, field);
      else if (v == "sum") tf.mode = TfMode::Overlapping;
      else if (v == "max") tf.mode = TfMode::Max;
      else throw InputError(file, field, "combine: expected sum or max, got \"" + v + "\"");
      continue;
    }
    std::vector<double> v;
    std::istringstream nums(line);
    std::string tok;
    while (nums >> tok) {
      char* end = nullptr;
      double x = std::strtod(tok.c_str(), &end);
      if (end == tok.c_str() || *end != '\0' || !std::isfinite(x))
        throw InputError(file, field, "expected a number, got \"" + tok + "\"");
      v.push_back(x);
    }
    tf.bands.push_back(vtkBand(v, tf.bands.size(), file, field));
  }
  if (tf.bands.empty()) throw InputError(file, "", "no trapezoids (expected lines of 8 numbers b0 b1 b2 b3 R G B A)");
  for (auto& b : tf.bands) b.shape.ramp = ramp;
  validateTransferFunction(tf, file);
  return tf;
}

bool looksLikePath(const std::string& s) {
  return s.find('/') != std::string::npos || s.find('.') != std::string::npos || std::filesystem::is_regular_file(s);
}

std::string readFile(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  if (!f) throw InputError(p.string(), "path", "cannot open the transfer-function file");
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace

TransferFunction parseTransferFunction(const std::string& text, const std::string& file) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) throw InputError(file, "", "empty transfer-function file");
  if (text[first] != '{' && text[first] != '[') return fromVtkText(text, file);
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range (406) for a number past double's range
    throw InputError(file, "", std::string("malformed JSON: ") + e.what());
  }
  if (!root.is_object()) throw InputError(file, "", "expected a JSON object, got " + typeName(root));
  if (root.contains("trapezoids") && !root.contains("bands")) return fromVtkJson(root, file);
  return fromLayerLensJson(root, file);
}

std::vector<std::filesystem::path> presetSearchPath() {
  std::vector<std::filesystem::path> dirs;
  if (const char* e = std::getenv("LAYERLENS_PRESETS"); e && *e) {
    std::string s = e;
    std::size_t start = 0;
    while (start <= s.size()) {
      std::size_t c = s.find(':', start);
      std::string part = s.substr(start, c == std::string::npos ? std::string::npos : c - start);
      if (!part.empty()) dirs.emplace_back(part);
      if (c == std::string::npos) break;
      start = c + 1;
    }
  }
  if (auto d = shareDir(); !d.empty()) dirs.push_back(d / "presets");
  std::vector<std::filesystem::path> out;
  for (auto& d : dirs) {
    std::error_code ec;
    if (std::filesystem::is_directory(d, ec)) out.push_back(std::filesystem::weakly_canonical(d, ec));
  }
  return out;
}

std::vector<PresetInfo> listPresets() {
  std::map<std::string, PresetInfo> found;
  for (const auto& d : presetSearchPath()) {
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(d, ec)) {
      if (e.path().extension() != ".json") continue;
      std::string name = e.path().stem().string();
      if (found.count(name)) continue;
      PresetInfo info{name, "", e.path()};
      try {
        info.description = parseTransferFunction(readFile(e.path()), e.path().string()).description;
      } catch (const Error& err) {
        info.description = std::string("(invalid: ") + err.what() + ")";
      }
      found[name] = info;
    }
  }
  std::vector<PresetInfo> out;
  for (auto& [k, v] : found) out.push_back(v);
  return out;
}

TransferFunction loadTransferFunction(const std::string& s) {
  if (s.empty()) throw InputError("", "transfer function", "expected a preset name or a file path, got an empty string");
  std::filesystem::path path;
  if (looksLikePath(s)) {
    path = s;
  } else {
    for (const auto& d : presetSearchPath())
      if (std::filesystem::is_regular_file(d / (s + ".json"))) {
        path = d / (s + ".json");
        break;
      }
    if (path.empty()) {
      std::string known;
      for (const auto& p : listPresets()) known += (known.empty() ? "" : ", ") + p.name;
      throw InputError(s, "preset", "no such preset or file (presets: " + (known.empty() ? "none found" : known) +
                                        "; set LAYERLENS_PRESETS to add folders)");
    }
  }
  TransferFunction tf = parseTransferFunction(readFile(path), path.string());
  if (tf.name.empty()) tf.name = path.stem().string();
  return tf;
}

std::string transferFunctionToJson(const TransferFunction& tf) {
  json root = json::object();
  root["format"] = "layerlens-tf-1";
  root["name"] = tf.name;
  if (!tf.description.empty()) root["description"] = tf.description;
  root["mode"] = modeName(tf.mode);
  root["units"] = unitsName(tf.units);
  root["opacityUnitVoxels"] = tidy(tf.opacityUnitVoxels);
  json bands = json::array();
  for (const auto& b : tf.bands) {
    const Trapezoid& t = b.shape;
    json jb = json::object();
    jb["name"] = b.name;
    jb["b0"] = tidy(t.b0);
    jb["b1"] = tidy(t.b1);
    jb["b2"] = tidy(t.b2);
    jb["b3"] = tidy(t.b3);
    jb["color"] = {tidy(t.r), tidy(t.g), tidy(t.b)};
    jb["opacity"] = tidy(t.opacity);
    jb["ramp"] = rampName(t.ramp);
    bands.push_back(jb);
  }
  root["bands"] = bands;
  return root.dump(2) + "\n";
}

void saveTransferFunction(const TransferFunction& tf, const std::filesystem::path& path) {
  validateTransferFunction(tf, path.string());
  const std::string text = transferFunctionToJson(tf);
  writeAtomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream f(tmp, std::ios::binary);
    f << text;
    f.close();
    if (!f) throw Error(ErrorKind::Io, tmp.string() + ": cannot write");
  });
}

}  // namespace ll
