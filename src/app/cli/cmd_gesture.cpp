// `layerlens gesture`: replay, record and evaluate hand-tracking sessions.
//   gesture replay FILE [--events] [--left-handed]   events as JSON lines, then a summary
//   gesture record [--leap-url URL] -o FILE [--seconds S]   a live stream -> LayerLens JSON lines
//   gesture eval [--data DIR] [--json] [--circles] [--slack S]   the measured table of docs/gesture.md
//                                          (--data default: $LAYERLENS_DATA/leap)
#include <algorithm>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "app/cli/commands.hpp"
#include "core/error.hpp"
#include "gesture/evaluation.hpp"
#include "gesture/event_json.hpp"
#include "gesture/live_recording.hpp"
#include "gesture/recording.hpp"

namespace ll::cli {
namespace {

using json = nlohmann::ordered_json;
using namespace ll::gesture;

struct ReplayArgs {
  std::string file;
  bool events = false, leftHanded = false;
};

struct RecordArgs {
  std::string url = LeapClientOptions{}.url;
  std::string out;
  double seconds = 10;
};

struct EvalArgs {
  std::string data;
  bool json = false, circles = false;
  double slack = CircleMatchParams{}.slackSeconds;
};

int runReplay(const ReplayArgs& a) {
  Recording rec = readRecording(a.file);
  RecognizerParams p;
  p.leftHanded = a.leftHanded;
  if (a.events)
    for (const auto& e : replayEvents(rec, p)) std::printf("%s\n", eventToJson(e).dump().c_str());
  RecordingEval ev = evaluateRecording(rec, p);
  std::printf("%s\n", summaryToJson(rec, ev).dump().c_str());
  return 0;
}

int runRecord(const RecordArgs& a, bool quiet) {
  if (a.out.empty()) throw InputError("", "-o", "an output file is required");
  const LiveRecordingResult r = recordLiveSession(a.url, a.out, a.seconds);
  const LeapClientStats& st = r.stats;
  if (!quiet)
    std::fprintf(stderr, "recorded %ld frames from %s in %.1f s (connects %d, reconnects %d, failures %d, rejected %ld%s%s)\n",
                 r.frames, a.url.c_str(), a.seconds, st.connects, st.reconnects, st.failures, st.rejected,
                 st.lastError.empty() ? "" : ", last: ", st.lastError.c_str());
  return st.connects > 0 ? 0 : 1;
}

// `eval --circles`: every detection with its verdict and what the service reported around it
// (its circles of any finger, and its other gestures, within +-0.5 s), then every reference with
// whether it was found. The material for judging a false positive by hand.
void printCircleDiagnostics(const Recording& rec, const RecordingEval& ev, const std::string& file, const CircleParams& cp,
                            const CircleMatchParams& m) {
  const char* verdict[] = {"TP", "FP", "ignored"};
  const char* fingers[] = {"thumb", "index", "middle", "ring", "pinky"};
  auto all = referenceCircles(rec, m, true), below = referenceCircles(rec, m, false);
  all.insert(all.end(), below.begin(), below.end());
  std::sort(all.begin(), all.end(), [](const CircleLabel& x, const CircleLabel& y) { return x.t0 < y.t0; });
  std::int64_t t0 = rec.frames.empty() ? 0 : rec.frames.front().timestampUs;
  // Every candidate turn: its verdict with the criteria off ("before") and as shipped.
  CircleScore before = matchCircles(ev.candidates, ev.references, ev.dontCare, m.slackSeconds);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < ev.candidates.size(); ++i) {
    const CircleLabel& d = ev.candidates[i];
    std::string now = d.alignment < cp.minAlignment    ? "rejected (alignment)"
                      : d.palmSwingDeg > cp.maxPalmSwingDeg ? "rejected (palm swing)"
                                                            : verdict[int(ev.circles.status[kept++])];
    std::printf("%s det %s (before: %s) t %.3f-%.3f hand %d finger %d (%s) swept %.0f deg radius %.1f mm duration %.3f s align %.4f palm swing %.2f deg | service:",
                file.c_str(), now.c_str(), verdict[int(before.status[i])], d.t0, d.t1, d.handId, d.fingerId,
                fingers[((d.fingerId % 10) + 10) % 10 % 5], d.progress * 360, d.radius, d.t1 - d.t0, d.alignment, d.palmSwingDeg);
    bool any = false;
    for (const auto& c : all)
      if (c.t0 <= d.t1 + 0.5 && d.t0 <= c.t1 + 0.5) {
        std::printf(" circle#%d p%d %.3f-%.3f progress %.2f r %.1f;", c.id, c.fingerId, c.t0, c.t1, c.progress, c.radius);
        any = true;
      }
    std::map<std::string, int> others;
    for (const auto& f : rec.frames) {
      double t = double(f.timestampUs - t0) * 1e-6;
      if (t < d.t0 - 0.5 || t > d.t1 + 0.5) continue;
      for (const auto& g : f.gestures)
        if (g.type != "circle") others[g.type]++;
    }
    for (const auto& [k, v] : others) { std::printf(" %s x%d frames;", k.c_str(), v); any = true; }
    std::printf("%s\n", any ? "" : " nothing");
  }
  for (std::size_t i = 0; i < ev.references.size(); ++i) {
    const CircleLabel& c = ev.references[i];
    std::printf("%s ref circle#%d %s t %.3f-%.3f hand %d finger %d progress %.2f radius %.1f\n", file.c_str(), c.id,
                ev.circles.found[i] > 0 ? "found" : "MISSED", c.t0, c.t1, c.handId, c.fingerId, c.progress, c.radius);
  }
}

int runEval(const EvalArgs& a) {
  std::filesystem::path dir = a.data;
  if (dir.empty()) {
    const char* root = std::getenv("LAYERLENS_DATA");
    if (!root || !*root) throw InputError("", "--data", "expected a folder of recordings (or LAYERLENS_DATA set)");
    dir = std::filesystem::path(root) / "leap";
  }
  if (!std::filesystem::is_directory(dir)) throw InputError(dir.string(), "--data", "expected a folder of recordings");
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".json" || e.path().extension() == ".jsonl") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  RecognizerParams p;
  CircleMatchParams m;
  m.slackSeconds = a.slack;
  std::vector<RecordingEval> evals;
  for (const auto& f : files) {
    Recording rec = readRecording(f);
    evals.push_back(evaluateRecording(rec, p, m));
    evals.back().name = f.filename().string();
    if (a.circles) printCircleDiagnostics(rec, evals.back(), evals.back().name, p.circle, m);
  }
  if (a.circles) return 0;
  if (!a.json) {
    std::printf("| recording | frames | 2-hand | poses found | events (pose/clutch/model/lens/layer) | circle refs | "
                "circles TP/FP/FN (ignored) | precision | recall | lens jitter px (raw) | model+lens frames |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  }
  const EvaluationSummary sum = summarizeEvaluations(evals, m);
  const CircleScore &total = sum.total, &hand = sum.hand, &loso = sum.loso;
  const int unlabelledDetections = sum.unlabelledDetections;
  const CircleThresholds& all = sum.selectedOnAll;
  for (const RecordingEval& ev : evals) {
    const CircleScore& c = ev.circles;
    auto count = [&](const char* k) { auto it = ev.eventsByType.find(k); return it == ev.eventsByType.end() ? 0 : it->second; };
    if (a.json) {
      json j = {{"file", ev.name}, {"frames", ev.frames}, {"two_hand_frames", ev.twoHandFrames},
                {"malformed", ev.malformed}, {"poses_found", ev.posesFound}, {"events_by_type", ev.eventsByType},
                {"labelled", ev.labelled}, {"reference_turns", c.referenceTurns}, {"detected_circles", ev.detections.size()},
                {"true_positives", c.truePositives}, {"false_positives", c.falsePositives},
                {"false_negatives", c.referenceTurns - c.foundTurns}, {"ignored", c.ignored},
                {"layer_events", ev.layerEvents}, {"lens_frames", ev.lensFrames},
                {"lens_hold_frames", ev.holdFrames}, {"lens_jitter_px", round6(ev.lensJitterPx)}, {"raw_jitter_px", round6(ev.rawJitterPx)},
                {"model_engaged_and_pointing_frames", ev.bothHandsFrames}, {"model_and_lens_event_frames", ev.modelAndLensFrames}};
      std::printf("%s\n", j.dump().c_str());
      continue;
    }
    std::string poses;
    for (const auto& [k, v] : ev.posesFound) poses += (poses.empty() ? "" : " ") + k + ":" + std::to_string(v);
    char jit[64] = "-", pr[32] = "-", rc[32] = "-";
    if (ev.lensFrames > 0) std::snprintf(jit, sizeof jit, "%.2f (%.2f)", ev.lensJitterPx, ev.rawJitterPx);
    if (ev.labelled && c.truePositives + c.falsePositives > 0) std::snprintf(pr, sizeof pr, "%.2f", c.precision());
    if (ev.labelled && c.referenceTurns > 0) std::snprintf(rc, sizeof rc, "%.2f", c.recall());
    std::printf("| %s%s | %d | %d | %s | %d/%d/%d/%d/%d | %d | %d/%d/%d (%d) | %s | %s | %s | %d |\n", ev.name.c_str(),
                ev.labelled ? "" : " (no labels)", ev.frames, ev.twoHandFrames, poses.c_str(), count("pose"), count("clutch"),
                count("model"), count("lens"), count("layer"), c.referenceTurns,
                ev.labelled ? c.truePositives : 0, ev.labelled ? c.falsePositives : int(ev.detections.size()),
                c.referenceTurns - c.foundTurns, c.ignored, pr, rc, jit, ev.modelAndLensFrames);
  }
  json sessions = json::array();
  for (const auto& h : sum.sessions) {
    sessions.push_back({{"held_out", h.recordings}, {"min_alignment", round6(h.chosen.minAlignment)},
                        {"max_palm_swing_deg", h.chosen.maxPalmSwingDeg}, {"tp", h.test.truePositives},
                        {"fp", h.test.falsePositives}, {"found", h.test.foundTurns}, {"turns", h.test.referenceTurns}});
  }
  json totalJson = {{"type", "total"}, {"recordings", evals.size()}, {"reference_turns", total.referenceTurns},
                    {"found_turns", total.foundTurns}, {"true_positives", total.truePositives},
                    {"false_positives", total.falsePositives}, {"ignored", total.ignored},
                    {"precision", round6(total.precision())}, {"recall", round6(total.recall())},
                    {"hand_precision", round6(hand.precision())}, {"hand_recall", round6(hand.recall())},
                    {"detections_in_unlabelled_recordings", unlabelledDetections},
                    {"loso_precision", round6(loso.precision())}, {"loso_recall", round6(loso.recall())},
                    {"loso_sessions", sessions},
                    {"selected_on_all", {{"min_alignment", round6(all.minAlignment)}, {"max_palm_swing_deg", all.maxPalmSwingDeg}}},
                    {"used", {{"min_alignment", p.circle.minAlignment}, {"max_palm_swing_deg", p.circle.maxPalmSwingDeg}}}};
  if (a.json) {
    std::printf("%s\n", totalJson.dump().c_str());
    return 0;
  }
  std::printf("\ncircles (recordings with service labels): per finger precision %.3f (%d/%d), recall %.3f (%d/%d), %d ignored;\n"
              "per hand precision %.3f (%d/%d), recall %.3f (%d/%d); %d detections in recordings without labels\n",
              total.precision(), total.truePositives, total.truePositives + total.falsePositives, total.recall(),
              total.foundTurns, total.referenceTurns, total.ignored, hand.precision(), hand.truePositives,
              hand.truePositives + hand.falsePositives, hand.recall(), hand.foundTurns, hand.referenceTurns,
              unlabelledDetections);
  std::printf("thresholds used: alignment >= %.2f, palm swing <= %g deg; selected on all labelled sessions: %.2f, %g deg\n",
              p.circle.minAlignment, p.circle.maxPalmSwingDeg, all.minAlignment, all.maxPalmSwingDeg);
  std::printf("leave one session out: precision %.3f (%d/%d), recall %.3f (%d/%d)\n", loso.precision(), loso.truePositives,
              loso.truePositives + loso.falsePositives, loso.recall(), loso.foundTurns, loso.referenceTurns);
  for (const auto& h : sessions)
    std::printf("  held out %s: alignment >= %.2f, swing <= %g -> TP %d FP %d, found %d/%d\n", h["held_out"].dump().c_str(),
                h["min_alignment"].get<double>(), h["max_palm_swing_deg"].get<double>(), h["tp"].get<int>(),
                h["fp"].get<int>(), h["found"].get<int>(), h["turns"].get<int>());
  return 0;
}

}  // namespace

void addGestureCommand(CLI::App& app, Context& ctx) {
  auto* sub = app.add_subcommand("gesture", "Hand-tracking sessions: replay, record, evaluate");
  sub->require_subcommand(1);

  auto replay = std::make_shared<ReplayArgs>();
  auto* r = sub->add_subcommand("replay", "Print the gesture events of a recording as JSON lines, then a summary");
  r->add_option("FILE", replay->file, "leapjs-playback JSON or LayerLens JSON lines")->required();
  r->add_flag("--events", replay->events, "Print every event (otherwise only the summary)");
  r->add_flag("--left-handed", replay->leftHanded, "Swap the hands: right turns the model, left steers the lens");
  r->callback([&ctx, replay] { ctx.run = [replay] { return runReplay(*replay); }; });

  auto record = std::make_shared<RecordArgs>();
  auto* w = sub->add_subcommand("record", "Record a live Leap/Ultraleap WebSocket stream to LayerLens JSON lines");
  w->add_option("--leap-url", record->url, "WebSocket URL of the tracking service (Leap Motion / Ultraleap)")
      ->capture_default_str();
  w->add_option("-o,--output", record->out, "Output file (.jsonl)")->required();
  w->add_option("--seconds", record->seconds, "How long to record")->capture_default_str();
  w->callback([&ctx, record] { ctx.run = [&ctx, record] { return runRecord(*record, ctx.quiet); }; });

  auto eval = std::make_shared<EvalArgs>();
  auto* e = sub->add_subcommand("eval", "Measure the recognizer on a folder of recordings (circles, poses, lens jitter)");
  e->add_option("--data", eval->data, "Folder of recordings (default: $LAYERLENS_DATA/leap)");
  e->add_flag("--json", eval->json, "JSON lines instead of a Markdown table");
  e->add_option("--slack", eval->slack, "Matching: intervals within this many seconds count as overlapping")->capture_default_str();
  e->add_flag("--circles", eval->circles, "List every circle detection and reference with its verdict instead");
  e->callback([&ctx, eval] { ctx.run = [eval] { return runEval(*eval); }; });
}

}  // namespace ll::cli
