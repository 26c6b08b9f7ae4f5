#include "report/eval_spec.hpp"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/install_paths.hpp"
#include "mri/pipeline.hpp"

namespace ll::report {

namespace fs = std::filesystem;
// ordered: the suites keep the file's order.
using json = nlohmann::ordered_json;

namespace {

// What each kind of case reads and measures. The measuring code is mri_eval.cpp; this table is
// the vocabulary the data file is checked against.
struct KindInfo {
  const char* name;
  std::vector<std::string> requiredFiles, optionalFiles;
  std::vector<std::pair<std::string, double>> params;      // name, default
  std::vector<std::string> numbers, texts;                 // metrics
  std::vector<std::pair<std::string, std::string>> needs;  // metric, the optional file it needs
};

const std::vector<KindInfo>& kinds() {
  static const std::vector<KindInfo> k = {
      {"skullstrip",
       {"head"},
       {"reference"},
       {{"reference_threshold", 0.5}, {"fill_holes", 0}},
       {"dice", "dice_raw", "p95_surface_voxels", "mean_surface_voxels", "p95_surface_mm", "mean_surface_mm",
        "seconds"},
       {"brain_volume_ml"},
       {{"dice", "reference"},
        {"dice_raw", "reference"},
        {"p95_surface_voxels", "reference"},
        {"mean_surface_voxels", "reference"},
        {"p95_surface_mm", "reference"},
        {"mean_surface_mm", "reference"}}},
      {"segmentation",
       {"brain", "mask", "seg"},
       {"pveseg"},
       {{"mask_threshold", 0.5}},
       {"dice_seg_csf", "dice_seg_gm", "dice_seg_wm", "dice_pveseg_csf", "dice_pveseg_gm", "dice_pveseg_wm",
        "seg_vs_pveseg_csf", "seg_vs_pveseg_gm", "seg_vs_pveseg_wm", "seconds"},
       {"pve_volumes_ml"},
       {{"dice_pveseg_csf", "pveseg"},
        {"dice_pveseg_gm", "pveseg"},
        {"dice_pveseg_wm", "pveseg"},
        {"seg_vs_pveseg_csf", "pveseg"},
        {"seg_vs_pveseg_gm", "pveseg"},
        {"seg_vs_pveseg_wm", "pveseg"}}},
      {"priors", {"t1", "gm", "wm"}, {}, {{"prior_threshold", 127.5}}, {"dice_gm", "dice_wm"}, {}, {}},
      {"pipeline", {"head"}, {}, {}, {"stage_seconds", "wall_seconds", "cpu_seconds"}, {"load_average"}, {}},
  };
  return k;
}

const KindInfo* kindInfo(const std::string& name) {
  for (const auto& k : kinds())
    if (name == k.name) return &k;
  return nullptr;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

bool contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

struct Reader {
  std::string file;

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw InputError(file, field, what);
  }
  void keys(const json& j, const std::string& field, const std::vector<std::string>& allowed) const {
    if (!j.is_object()) fail(field, std::string("expected an object, got ") + j.type_name());
    for (auto it = j.begin(); it != j.end(); ++it)
      if (!contains(allowed, it.key()))
        fail(field.empty() ? it.key() : field + "." + it.key(),
             "unknown key (expected one of: " + joined(allowed) + ")");
  }
  std::string str(const json& j, const std::string& field) const {
    if (!j.is_string()) fail(field, std::string("expected a string, got ") + j.type_name());
    return j.get<std::string>();
  }
  const json& arr(const json& j, const std::string& field) const {
    if (!j.is_array()) fail(field, std::string("expected an array, got ") + j.type_name());
    return j;
  }
};

EvalCase parseCase(const Reader& rd, const json& j, const std::string& f) {
  rd.keys(j, f, {"kind", "title", "files", "params", "qc", "note", "rows"});
  EvalCase c;
  if (!j.contains("kind")) rd.fail(f + ".kind", "missing");
  c.kind = rd.str(j["kind"], f + ".kind");
  const KindInfo* k = kindInfo(c.kind);
  if (!k) {
    std::vector<std::string> names;
    for (const auto& x : kinds()) names.push_back(x.name);
    rd.fail(f + ".kind", "expected one of " + joined(names) + ", got \"" + c.kind + "\"");
  }
  if (j.contains("title")) c.title = rd.str(j["title"], f + ".title");
  if (j.contains("qc")) {
    c.qc = rd.str(j["qc"], f + ".qc");
    if (c.qc.empty() || fs::path(c.qc).filename() != fs::path(c.qc))
      rd.fail(f + ".qc", "expected a file name (no folders), got \"" + c.qc + "\"");
  }
  if (j.contains("note")) c.note = rd.str(j["note"], f + ".note");
  // files
  std::vector<std::string> roles = k->requiredFiles;
  roles.insert(roles.end(), k->optionalFiles.begin(), k->optionalFiles.end());
  if (!j.contains("files")) rd.fail(f + ".files", "missing (expected " + joined(k->requiredFiles) + ")");
  rd.keys(j["files"], f + ".files", roles);
  for (auto it = j["files"].begin(); it != j["files"].end(); ++it) {
    const std::string field = f + ".files." + it.key();
    std::string p = rd.str(it.value(), field);
    if (p.empty() || fs::path(p).is_absolute())
      rd.fail(field, "expected a path relative to the data folder, got \"" + p + "\"");
    c.files[it.key()] = std::move(p);
  }
  for (const auto& r : k->requiredFiles)
    if (!c.files.count(r))
      rd.fail(f + ".files." + r, "missing (a " + c.kind + " case needs " + joined(k->requiredFiles) + ")");
  // params
  std::vector<std::string> pnames;
  for (const auto& [n, d] : k->params) {
    pnames.push_back(n);
    c.params[n] = d;
  }
  if (j.contains("params")) {
    rd.keys(j["params"], f + ".params", pnames);
    for (auto it = j["params"].begin(); it != j["params"].end(); ++it) {
      const json& v = it.value();
      if (v.is_boolean())
        c.params[it.key()] = v.get<bool>() ? 1.0 : 0.0;
      else if (v.is_number())
        c.params[it.key()] = v.get<double>();
      else
        rd.fail(f + ".params." + it.key(),
                std::string("expected a number or true/false, got ") + v.type_name());
    }
  }
  // rows
  if (!j.contains("rows"))
    rd.fail(f + ".rows", "missing (expected an array of {metric, label, target, digits})");
  const json& rows = rd.arr(j["rows"], f + ".rows");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string rf = f + ".rows[" + std::to_string(i) + "]";
    rd.keys(rows[i], rf, {"metric", "label", "target", "digits"});
    EvalRowSpec r;
    if (!rows[i].contains("metric")) rd.fail(rf + ".metric", "missing");
    if (!rows[i].contains("label")) rd.fail(rf + ".label", "missing");
    r.metric = rd.str(rows[i]["metric"], rf + ".metric");
    r.label = rd.str(rows[i]["label"], rf + ".label");
    const bool number = contains(k->numbers, r.metric), text = contains(k->texts, r.metric);
    if (!number && !text)
      rd.fail(rf + ".metric", "expected a metric of a " + c.kind + " case (" +
                                  joined(evalKindMetrics(c.kind)) + "), got \"" + r.metric + "\"");
    for (const auto& [metric, role] : k->needs)
      if (metric == r.metric && !c.files.count(role))
        rd.fail(rf + ".metric", "\"" + r.metric + "\" needs files." + role);
    if (rows[i].contains("target")) {
      if (text) rd.fail(rf + ".target", "\"" + r.metric + "\" is a text, it takes no target");
      r.target = parseTarget(rd.str(rows[i]["target"], rf + ".target"), rd.file, rf + ".target");
    }
    if (rows[i].contains("digits")) {
      const json& d = rows[i]["digits"];
      if (!d.is_number_integer() || d.get<int>() < 0 || d.get<int>() > 9)
        rd.fail(rf + ".digits", "expected an integer 0..9");
      r.digits = d.get<int>();
    }
    c.rows.push_back(std::move(r));
  }
  return c;
}

}  // namespace

std::vector<std::string> evalKindMetrics(const std::string& kind) {
  const KindInfo* k = kindInfo(kind);
  if (!k) return {};
  std::vector<std::string> m = k->numbers;
  m.insert(m.end(), k->texts.begin(), k->texts.end());
  return m;
}

const EvalSuite* EvalSpec::find(const std::string& name) const {
  for (const auto& s : suites)
    if (s.name == name) return &s;
  return nullptr;
}

std::vector<std::string> EvalSpec::names() const {
  std::vector<std::string> n;
  for (const auto& s : suites) n.push_back(s.name);
  n.push_back("all");
  return n;
}

EvalSpec parseEvalSpec(const std::string& text, const fs::path& path) {
  Reader rd{path.string()};
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number past double
    rd.fail("", std::string("malformed JSON: ") + e.what());
  }
  rd.keys(root, "", {"format", "description", "suites", "all"});
  if (!root.contains("format")) rd.fail("format", "missing (expected \"layerlens-eval/1\")");
  const std::string format = rd.str(root["format"], "format");
  if (format != "layerlens-eval/1")
    rd.fail("format", "expected \"layerlens-eval/1\", got \"" + format + "\"");
  EvalSpec spec;
  spec.file = path;
  if (root.contains("description")) spec.description = rd.str(root["description"], "description");
  if (!root.contains("suites")) rd.fail("suites", "missing (expected an object of named suites)");
  const json& suites = root["suites"];
  if (!suites.is_object() || suites.empty()) rd.fail("suites", "expected a non-empty object of named suites");
  for (auto it = suites.begin(); it != suites.end(); ++it) {
    const std::string f = "suites." + it.key();
    if (it.key() == "all") rd.fail(f, "\"all\" is not a suite name (it runs the suites listed in \"all\")");
    rd.keys(it.value(), f, {"description", "bias_methods", "cases"});
    EvalSuite s;
    s.name = it.key();
    if (it.value().contains("description"))
      s.description = rd.str(it.value()["description"], f + ".description");
    if (it.value().contains("bias_methods")) {
      const json& m = rd.arr(it.value()["bias_methods"], f + ".bias_methods");
      for (std::size_t i = 0; i < m.size(); ++i) {
        const std::string mf = f + ".bias_methods[" + std::to_string(i) + "]";
        s.biasMethods.push_back(rd.str(m[i], mf));
        if (!mri::parseBiasMethod(s.biasMethods.back())) rd.fail(mf, "expected inloop, n4, both or none");
      }
    }
    if (!it.value().contains("cases")) rd.fail(f + ".cases", "missing");
    const json& cases = rd.arr(it.value()["cases"], f + ".cases");
    if (cases.empty()) rd.fail(f + ".cases", "expected at least one case");
    for (std::size_t i = 0; i < cases.size(); ++i)
      s.cases.push_back(parseCase(rd, cases[i], f + ".cases[" + std::to_string(i) + "]"));
    spec.suites.push_back(std::move(s));
  }
  if (root.contains("all")) {
    const json& a = rd.arr(root["all"], "all");
    for (std::size_t i = 0; i < a.size(); ++i) {
      std::string n = rd.str(a[i], "all[" + std::to_string(i) + "]");
      if (!spec.find(n)) rd.fail("all[" + std::to_string(i) + "]", "no suite named \"" + n + "\"");
      spec.all.push_back(std::move(n));
    }
  } else {
    for (const auto& s : spec.suites) spec.all.push_back(s.name);
  }
  return spec;
}

EvalSpec readEvalSpec(const fs::path& file) {
  std::ifstream f(file, std::ios::binary);
  if (!f) throw InputError(file.string(), "", "cannot open the evaluation data file");
  std::ostringstream ss;
  ss << f.rdbuf();
  return parseEvalSpec(ss.str(), file);
}

fs::path defaultEvalSpecPath() {
  const fs::path share = shareDir();
  return share.empty() ? fs::path("share/layerlens/eval/mri.json") : share / "eval" / "mri.json";
}

}  // namespace ll::report
