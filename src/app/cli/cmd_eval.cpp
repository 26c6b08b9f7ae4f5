// `layerlens eval SUITE --data DIR`: scores the MRI pipeline on the shared reference scans and
// prints metric / target / measured (docs/mri.md). The datasets and targets come from a data
// file (default: share/layerlens/eval/mri.json beside the executable's bin/; --spec FILE);
// the measuring is report::runEval.
//
// Exit status: 0 every target met, 3 it ran but a target was not met, 2 bad input (a missing
// data file, a malformed spec), 1 internal error.
#include <cstdio>
#include <filesystem>
#include <string>

#include "app/cli/commands.hpp"
#include "app/cli/exit_codes.hpp"
#include "core/error.hpp"
#include "report/eval_spec.hpp"
#include "report/mri_eval.hpp"
#include "scene/read_options_cli.hpp"

namespace ll::cli {
namespace {

struct EvalArgs {
  std::string what = "all", data, out = "eval-mri", bias, spec;
  int threads = -1;
  double memCapGiB = 0;
};

int runEval(const EvalArgs& a, const Context& ctx) {
  report::EvalOptions o;
  o.data = a.data;
  o.out = a.out;
  o.threads = a.threads >= 0 ? a.threads : ctx.threads;
  o.memoryCap = scene::memoryCapBytes(a.memCapGiB);
  if (!a.bias.empty()) {
    o.bias = mri::parseBiasMethod(a.bias);
    if (!o.bias) throw InputError("", "--bias", "expected inloop, n4, both or none");
  }
  const report::EvalSpec spec =
      report::readEvalSpec(a.spec.empty() ? report::defaultEvalSpecPath() : std::filesystem::path(a.spec));
  // Progress of the long stages and the measured numbers and case titles as they come, through
  // the run's reporter (quiet under --quiet); the table is printed at the end.
  const Sinks sinks = ctx.sinks();
  report::EvalTable table;
  report::runEval(spec, a.what, o, table, sinks);
  std::fputs(table.markdown().c_str(), stdout);
  return table.allTargetsMet() ? 0 : kExitTargetMissed;
}

}  // namespace

void addEvalCommand(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<EvalArgs>();
  auto* sub =
      app.add_subcommand("eval",
                         "Score the MRI pipeline on the shared reference scans (metric / target / measured); "
                         "exit 0 all targets met, 3 a target not met");
  sub->add_option(
         "what", a->what,
         "Suite of the data file: skullstrip, tissue, bias (compare bias-field methods), speed, or all")
      ->capture_default_str();
  sub->add_option("--data", a->data, "The shared data folder (holds groundtruth/ and mri/)")->required();
  sub->add_option("--spec", a->spec,
                  "Evaluation data file: datasets and targets (default: share/layerlens/eval/mri.json)");
  sub->add_option("-o,--output,--out", a->out, "Folder for the QC pictures")->capture_default_str();
  sub->add_option("--bias", a->bias, "Bias method for skullstrip/tissue/speed (default: the pipeline's)");
  sub->add_option("--threads", a->threads, "Worker threads (0 = all cores)")->check(CLI::NonNegativeNumber);
  scene::addMemoryCapOption(*sub, a->memCapGiB);
  sub->callback([a, &ctx] { ctx.run = [a, &ctx] { return runEval(*a, ctx); }; });
}

}  // namespace ll::cli
