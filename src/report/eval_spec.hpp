#pragma once
// The evaluation's datasets and targets, read from a data file (eval/mri.json in the source
// tree, share/layerlens/eval/mri.json installed; format in docs/mri.md "Evaluation data file").
// The binary knows how to measure (the case kinds and their metrics); the file says on which
// files, with which labels, and against which targets.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "report/eval_table.hpp"

namespace ll::report {

struct EvalRowSpec {
  std::string metric;  // a metric of the case's kind (evalKindMetrics)
  std::string label;   // the table's metric column; "{threads}" and "{stage}" are filled in
  Target target;       // none: a reported number
  int digits = 2;      // decimals of the measured number
};

struct EvalCase {
  std::string kind;                          // skullstrip | segmentation | priors | pipeline
  std::string title;                         // logged when the case starts ("" : none)
  std::map<std::string, std::string> files;  // role -> path relative to the data folder
  std::map<std::string, double> params;      // every parameter of the kind (defaults filled in)
  std::string qc;                            // QC picture in the output folder ("" : none)
  std::string note;                          // appended to the case's text rows
  std::vector<EvalRowSpec> rows;
};

struct EvalSuite {
  std::string name, description;
  std::vector<std::string> biasMethods;  // non-empty: every case once per method, rows tagged " [method]"
  std::vector<EvalCase> cases;
};

struct EvalSpec {
  std::filesystem::path file;
  std::string description;
  std::vector<EvalSuite> suites;  // in the file's order
  std::vector<std::string> all;   // the suites "all" runs
  const EvalSuite* find(const std::string& name) const;
  std::vector<std::string> names() const;  // the suites' names and "all"
};

// Throws InputError(file, field, what was expected) on anything malformed: bad JSON, unknown
// keys, kinds, metrics, file roles or parameters, bad targets, missing required files.
EvalSpec parseEvalSpec(const std::string& text, const std::filesystem::path& file);
EvalSpec readEvalSpec(const std::filesystem::path& file);

// <directory of the running executable>/../share/layerlens/eval/mri.json: where the build tree
// and the install put it (found like the presets, relative to the executable).
std::filesystem::path defaultEvalSpecPath();

// The metrics a case kind measures (numbers, then texts); empty for an unknown kind.
std::vector<std::string> evalKindMetrics(const std::string& kind);

}  // namespace ll::report
