// `layerlens gesture`: replay, record and evaluate hand-tracking sessions.
//   gesture replay FILE [--events] [--left-handed]   events as JSON lines, then a summary
//   gesture record [--url URL] -o FILE [--seconds S] a live stream -> LayerLens JSON lines
//   gesture eval [--data DIR] [--json]               the measured table of docs/gesture.md
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "app/cli/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "gesture/evaluation.hpp"
#include "gesture/leap_client.hpp"
#include "gesture/recording.hpp"

namespace ll::cli {
namespace {

using json = nlohmann::ordered_json;
using namespace ll::gesture;

double round6(double v) { return std::round(v * 1e6) / 1e6; }
json v3(const Vec3& v) { return json::array({round6(v.x), round6(v.y), round6(v.z)}); }

json eventToJson(const GestureEvent& e) {
  json j = {{"t", round6(e.t)}, {"type", eventTypeName(e.type)}, {"side", sideName(e.side)}, {"hand", e.handId}};
  switch (e.type) {
    case EventType::Pose: j["pose"] = poseName(e.pose); break;
    case EventType::Clutch: j["engaged"] = e.engaged; break;
    case EventType::Model:
      j["rotation"] = {round6(e.rotation.w), round6(e.rotation.x), round6(e.rotation.y), round6(e.rotation.z)};
      j["angle_deg"] = round6(e.rotation.angle() * 180 / M_PI);
      j["translation_mm"] = v3(e.translation);
      break;
    case EventType::Lens:
      j["x"] = round6(e.lensX);
      j["y"] = round6(e.lensY);
      j["radius"] = round6(e.lensRadius);
      break;
    case EventType::Layer:
      j["step"] = e.layerStep;
      j["direction"] = e.layerStep > 0 ? "clockwise" : "counterclockwise";
      j["radius_mm"] = round6(e.circle.radius);
      j["turns"] = round6(e.circle.turns);
      j["duration_s"] = round6(e.circle.t1 - e.circle.t0);
      break;
  }
  return j;
}

json summaryJson(const Recording& rec, const RecordingEval& ev) {
  json s = {{"type", "summary"},
            {"file", rec.source},
            {"format", rec.format},
            {"frames", ev.frames},
            {"seconds", round6(ev.seconds)},
            {"malformed", ev.malformed},
            {"hands_seen", ev.handIds},
            {"two_hand_frames", ev.twoHandFrames},
            {"poses_found", ev.posesFound},
            {"events_by_type", ev.eventsByType}};
  if (!rec.firstMalformed.empty()) s["first_malformed"] = rec.firstMalformed;
  return s;
}

struct ReplayArgs {
  std::string file;
  bool events = false, leftHanded = false;
};

struct RecordArgs {
  std::string url = "ws://127.0.0.1:6437/v6.json";
  std::string out;
  double seconds = 10;
};

struct EvalArgs {
  std::string data;
  bool json = false;
};

int runReplay(const ReplayArgs& a) {
  Recording rec = readRecording(a.file);
  RecognizerParams p;
  p.leftHanded = a.leftHanded;
  if (a.events)
    for (const auto& e : replayEvents(rec, p)) std::printf("%s\n", eventToJson(e).dump().c_str());
  RecordingEval ev = evaluateRecording(rec, p);
  std::printf("%s\n", summaryJson(rec, ev).dump().c_str());
  return 0;
}

int runRecord(const RecordArgs& a, bool quiet) {
  if (a.out.empty()) throw InputError("", "-o", "an output file is required");
  if (!(a.seconds > 0)) throw InputError("", "--seconds", "expected a positive duration");
  LeapClientStats st;
  long written = 0;
  writeAtomically(a.out, [&](const std::filesystem::path& tmp) {
    std::ofstream os(tmp, std::ios::binary);
    if (!os) throw Error(ErrorKind::Io, tmp.string() + ": cannot open for writing");
    writeJsonLinesHeader(os, a.url);
    std::mutex mu;
    LeapClientOptions o;
    o.url = a.url;
    LeapClient client(o, [&](const HandFrame& f) {
      std::lock_guard<std::mutex> lk(mu);
      writeJsonLinesFrame(os, f);
      ++written;
    });
    client.start();
    auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(a.seconds);
    while (std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    client.stop();
    st = client.stats();
    os.flush();
    if (!os) throw Error(ErrorKind::Io, tmp.string() + ": write failed");
  });
  if (!quiet)
    std::fprintf(stderr, "recorded %ld frames from %s in %.1f s (connects %d, failures %d, malformed %ld%s%s)\n", written,
                 a.url.c_str(), a.seconds, st.connects, st.failures, st.malformed, st.lastError.empty() ? "" : ", last: ",
                 st.lastError.c_str());
  return st.connects > 0 ? 0 : 1;
}

int runEval(const EvalArgs& a) {
  std::filesystem::path dir = a.data;
  if (!std::filesystem::is_directory(dir)) throw InputError(a.data, "--data", "expected a folder of recordings");
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".json" || e.path().extension() == ".jsonl") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  RecognizerParams p;
  int tp = 0, fp = 0, refs = 0, hit = 0, ignored = 0, unlabelledDetections = 0;
  int htp = 0, hfp = 0, hrefs = 0, hhit = 0;
  if (!a.json) {
    std::printf("| recording | frames | 2-hand | poses found | events (pose/clutch/model/lens/layer) | ref circles | "
                "detected (TP/FP/ignored) | refs found | lens jitter px (raw) | model+lens frames |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  }
  for (const auto& f : files) {
    Recording rec = readRecording(f);
    RecordingEval ev = evaluateRecording(rec, p);
    // Precision needs labels: recordings made with the service's gestures off have none at all.
    if (ev.labelled) {
      tp += ev.truePositives;
      fp += ev.falsePositives;
      ignored += ev.ignoredDetections;
      refs += int(ev.references.size());
      hit += ev.matchedReferences;
      htp += ev.handTruePositives;
      hfp += ev.handFalsePositives;
      hrefs += ev.handReferences;
      hhit += ev.handMatchedReferences;
    } else {
      unlabelledDetections += int(ev.detections.size());
    }
    auto count = [&](const char* k) { auto it = ev.eventsByType.find(k); return it == ev.eventsByType.end() ? 0 : it->second; };
    if (a.json) {
      json j = {{"file", f.filename().string()}, {"frames", ev.frames}, {"two_hand_frames", ev.twoHandFrames},
                {"malformed", ev.malformed}, {"poses_found", ev.posesFound}, {"events_by_type", ev.eventsByType},
                {"reference_circles", ev.references.size()}, {"detected_circles", ev.detections.size()},
                {"true_positives", ev.truePositives}, {"false_positives", ev.falsePositives},
                {"ignored", ev.ignoredDetections}, {"references_found", ev.matchedReferences},
                {"layer_events", ev.layerEvents}, {"lens_frames", ev.lensFrames},
                {"labelled", ev.labelled}, {"lens_hold_frames", ev.holdFrames}, {"lens_jitter_px", round6(ev.lensJitterPx)}, {"raw_jitter_px", round6(ev.rawJitterPx)},
                {"model_engaged_and_pointing_frames", ev.bothHandsFrames}, {"model_and_lens_event_frames", ev.modelAndLensFrames}};
      std::printf("%s\n", j.dump().c_str());
    } else {
      std::string poses;
      for (const auto& [k, v] : ev.posesFound) poses += (poses.empty() ? "" : " ") + k + ":" + std::to_string(v);
      char jit[64] = "-";
      if (ev.lensFrames > 0) std::snprintf(jit, sizeof jit, "%.2f (%.2f)", ev.lensJitterPx, ev.rawJitterPx);
      std::printf("| %s%s | %d | %d | %s | %d/%d/%d/%d/%d | %zu | %zu (%d/%d/%d) | %d | %s | %d |\n", f.filename().c_str(),
                  ev.labelled ? "" : " (no labels)",
                  ev.frames, ev.twoHandFrames, poses.c_str(), count("pose"), count("clutch"), count("model"), count("lens"),
                  count("layer"), ev.references.size(), ev.detections.size(), ev.truePositives, ev.falsePositives,
                  ev.ignoredDetections, ev.matchedReferences, jit, ev.modelAndLensFrames);
    }
  }
  auto ratio = [](int a, int b) { return b > 0 ? double(a) / b : 1.0; };
  json total = {{"type", "total"}, {"recordings", files.size()}, {"reference_circles", refs}, {"references_found", hit},
                {"true_positives", tp}, {"false_positives", fp}, {"ignored", ignored},
                {"precision", round6(ratio(tp, tp + fp))}, {"recall", round6(ratio(hit, refs))},
                {"hand_precision", round6(ratio(htp, htp + hfp))}, {"hand_recall", round6(ratio(hhit, hrefs))},
                {"detections_in_unlabelled_recordings", unlabelledDetections}};
  if (a.json) {
    std::printf("%s\n", total.dump().c_str());
  } else {
    std::printf("\ncircles (recordings with service labels): per finger precision %.3f (%d/%d), recall %.3f (%d/%d), %d ignored;\n"
                "per hand precision %.3f (%d/%d), recall %.3f (%d/%d); %d detections in recordings without labels\n",
                ratio(tp, tp + fp), tp, tp + fp, ratio(hit, refs), hit, refs, ignored, ratio(htp, htp + hfp), htp, htp + hfp,
                ratio(hhit, hrefs), hhit, hrefs, unlabelledDetections);
  }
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
  w->add_option("--url", record->url, "WebSocket of the tracking service")->capture_default_str();
  w->add_option("-o,--output", record->out, "Output file (.jsonl)")->required();
  w->add_option("--seconds", record->seconds, "How long to record")->capture_default_str();
  w->callback([&ctx, record] { ctx.run = [&ctx, record] { return runRecord(*record, ctx.quiet); }; });

  auto eval = std::make_shared<EvalArgs>();
  eval->data = "../shared/data/leap";
  auto* e = sub->add_subcommand("eval", "Measure the recognizer on a folder of recordings (circles, poses, lens jitter)");
  e->add_option("--data", eval->data, "Folder of recordings")->capture_default_str();
  e->add_flag("--json", eval->json, "JSON lines instead of a Markdown table");
  e->callback([&ctx, eval] { ctx.run = [eval] { return runEval(*eval); }; });
}

}  // namespace ll::cli
