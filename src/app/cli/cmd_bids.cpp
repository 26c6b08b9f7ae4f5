// `layerlens bids BIDS_DIR OUTPUT_DIR participant|group`: the BIDS App (docs/bids.md). Options
// only; the work is ll::bids.
#include <cstdio>
#include <memory>

#include "app/cli/commands.hpp"
#include "bids/dataset.hpp"
#include "bids/group.hpp"
#include "bids/participant.hpp"
#include "core/error.hpp"
#include "scene/read_options_cli.hpp"

namespace ll::cli {
namespace {

struct BidsArgs {
  std::string bidsDir, outDir, level;
  std::vector<std::string> participants, sessions;
  bool skipExisting = false, list = false;
  std::string bias = mri::biasMethodName(mri::PipelineOptions{}.bias);
  double frac = 0.5, memCapGiB = 0;
  int threads = -1;
};

int runBids(const BidsArgs& a, const Context& ctx) {
  const Sinks sinks = ctx.sinks();
  bids::ParticipantOptions o;
  o.memoryCap = scene::memoryCapBytes(a.memCapGiB);
  const auto bias = mri::parseBiasMethod(a.bias);
  if (!bias) throw InputError("", "--bias", "expected one of inloop, n4, both, none; got '" + a.bias + "'");
  o.bias = *bias;
  const std::vector<bids::T1wScan> scans = bids::findT1wScans(a.bidsDir, {a.participants, a.sessions});
  if (a.list) {
    for (const std::string& label : bids::participantLabels(scans)) std::printf("%s\n", label.c_str());
    return 0;
  }
  if (a.level == "group") {
    bids::runGroup(a.bidsDir, a.outDir, scans, sinks);
    return 0;
  }
  o.frac = a.frac;
  o.threads = a.threads >= 0 ? a.threads : ctx.threads;
  o.skipExisting = a.skipExisting;
  const bids::ParticipantResult r = bids::runParticipants(a.bidsDir, a.outDir, scans, o, sinks);
  const int failed = r.failed();
  if (failed == 0) return 0;
  // The first failure's message (the reader's, for an unreadable T1: it names the file) is the
  // command's error line.
  for (const auto& s : r.scans)
    if (s.state == bids::ScanStatus::State::Failed)
      throw Error(s.inputError ? ErrorKind::Input : ErrorKind::Internal,
                  failed == 1 ? s.message
                              : std::to_string(failed) + " of " + std::to_string(r.scans.size()) +
                                    " scans failed; first: " + s.message);
  return 0;
}

}  // namespace

void addBidsCommand(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<BidsArgs>();
  auto* sub = app.add_subcommand(
      "bids",
      "BIDS App: layer every T1w of a BIDS dataset (participant) into BIDS-Derivatives, then report (group)");
  sub->add_option("BIDS_DIR", a->bidsDir, "BIDS dataset (with dataset_description.json)")->required();
  sub->add_option("OUTPUT_DIR", a->outDir, "Output folder; derivatives go to OUTPUT_DIR/layerlens")
      ->required();
  sub->add_option("ANALYSIS_LEVEL", a->level, "participant (one job per subject) or group (report over all)")
      ->required()
      ->check(CLI::IsMember({"participant", "group"}));
  sub->add_option("--participant-label", a->participants,
                  "Subjects to process (labels, with or without sub-)");
  sub->add_option("--session-label", a->sessions, "Sessions to process (labels, with or without ses-)");
  sub->add_flag("--skip-existing", a->skipExisting,
                "Write only missing derivatives; skip scans that are complete");
  sub->add_option("--frac", a->frac, "Brain extraction's fractional threshold (layerlens mri -f)")
      ->capture_default_str();
  sub->add_option("--bias", a->bias, "Bias field: n4, inloop, both, none (layerlens mri --bias)")
      ->capture_default_str();
  scene::addMemoryCapOption(*sub, a->memCapGiB);
  sub->add_option("--threads", a->threads, "Worker threads (0 = all cores)")->check(CLI::NonNegativeNumber);
  sub->add_flag(
      "--list-participants", a->list,
      "Print the participant labels found (after the filters and .bidsignore), one a line, and exit");
  sub->callback([a, &ctx] { ctx.run = [a, &ctx] { return runBids(*a, ctx); }; });
}

}  // namespace ll::cli
