#pragma once
// Scores the MRI pipeline (ll::mri) on reference scans, as an EvalSpec (eval_spec.hpp) says:
// brain extraction against reference masks, tissue classes against FAST's labels and the ICBM
// priors, and the whole pipeline's time. `layerlens eval` is this plus the Markdown table.
#include <filesystem>
#include <optional>
#include <string>

#include "core/progress.hpp"
#include "mri/pipeline.hpp"
#include "report/eval_spec.hpp"
#include "report/eval_table.hpp"

namespace ll::report {

struct EvalOptions {
  std::filesystem::path data;              // the data folder the spec's file paths are relative to
  std::filesystem::path out = "eval-mri";  // QC pictures
  int threads = 0;                         // 0: all cores
  std::optional<mri::BiasMethod> bias;     // for suites without bias_methods (default: the pipeline's)
  // --mem-cap-gib: what one case holds at once (its volumes, then the pipeline's buffers,
  // mri/footprint.hpp) within it; a case over it is refused (InputError naming the figure)
  // before the allocation that would pass it.
  std::uint64_t memoryCap = kDefaultMemoryCap;
};

// Runs one suite, or "all" (spec.all in order), appending rows to `table`. Throws InputError for
// an unknown suite name, a missing / unreadable data file (naming the file) or a case over the
// memory cap.
void runEval(const EvalSpec& spec, const std::string& suite, const EvalOptions& options, EvalTable& table,
             const Sinks& sinks = {});

}  // namespace ll::report
