// The real Leap recordings (../shared/data/leap): every file reads; the evaluation criteria of
// docs/gesture.md hold. These are the numbers `layerlens gesture eval` prints.
#include <gtest/gtest.h>

#include <map>

#include "gesture/evaluation.hpp"
#include "support/test_data.hpp"

using namespace ll::gesture;

namespace {

const Recording& rec(const std::string& name) {
  static std::map<std::string, Recording> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, readRecording(ll::test::dataPath("leap/" + name))).first;
  return it->second;
}

#define NEED(name) LL_REQUIRE_DATA(ll::test::dataPath(std::string("leap/") + (name)))

}  // namespace

TEST(Recordings, AllFormatsRead) {
  struct Want {
    const char* file;
    std::size_t frames;
    const char* format;
  };
  for (const Want& w : {Want{"gun.json", 134, "leapjs-playback/0.1"}, Want{"HandSplay-110fps.json", 288, "leapjs-playback/1"},
                        Want{"pinch-57fps.json", 133, "leapjs-playback/2"}, Want{"three-claps.json", 403, "leapjs-playback/0.1"}}) {
    NEED(w.file);
    const Recording& r = rec(w.file);
    EXPECT_EQ(r.frames.size(), w.frames) << w.file;
    EXPECT_EQ(r.malformed, 0) << w.file << ": " << r.firstMalformed;
    EXPECT_EQ(r.format, w.format);
  }
  const Recording& p = rec("pinch-57fps.json");
  ASSERT_FALSE(p.frames.empty());
  EXPECT_EQ(p.frames[0].hands.at(0).fingers.size(), 5u);
  EXPECT_TRUE(p.frames[0].hasInteractionBox);
  // Frames of three-claps have two hands, one of each side.
  const HandFrame& f = rec("three-claps.json").frames.at(100);
  ASSERT_EQ(f.hands.size(), 2u);
  EXPECT_NE(f.hand(Side::Left), nullptr);
  EXPECT_NE(f.hand(Side::Right), nullptr);
}

TEST(Recordings, NoLayerChangesWithoutCircling) {
  for (const char* name : {"HandSplay-110fps.json", "grab.json", "gun.json", "wave.json", "brian.json"}) {
    NEED(name);
    int layers = 0, lens = 0;
    for (const auto& e : replayEvents(rec(name), {})) {
      layers += e.type == EventType::Layer;
      lens += e.type == EventType::Lens;
    }
    EXPECT_EQ(layers, 0) << name;
    EXPECT_GT(lens, 0) << name;  // the right hand was there and steered the lens
  }
}

TEST(Recordings, GunGivesASteadyLens) {
  NEED("gun.json");
  RecordingEval ev = evaluateRecording(rec("gun.json"), {});
  EXPECT_EQ(ev.posesFound.count("point"), 1u);
  EXPECT_EQ(ev.posesFound.size(), 1u);  // pointing throughout
  EXPECT_GT(ev.holdFrames, 30);
  EXPECT_LT(ev.lensJitterPx, 2.0);
  EXPECT_LT(ev.lensJitterPx, ev.rawJitterPx);  // the filter is what makes it steady
}

TEST(Recordings, TwoHandsDriveModelAndLensAtOnce) {
  for (const char* name : {"confidence2.json", "three-claps.json"}) {
    NEED(name);
    RecordingEval ev = evaluateRecording(rec(name), {});
    EXPECT_GT(ev.eventsByType["model"], 100) << name;
    EXPECT_GT(ev.eventsByType["lens"], 100) << name;
    EXPECT_GT(ev.bothHandsFrames, ev.frames / 2) << name;
    EXPECT_GT(ev.modelAndLensFrames, 100) << name;
    // Rotation really happens (not only translation).
    double angle = 0;
    for (const auto& e : replayEvents(rec(name), {}))
      if (e.type == EventType::Model) angle += e.rotation.angle();
    EXPECT_GT(angle, 0.2) << name;
  }
  // Left-handed, the roles swap: the right hand now turns the model.
  RecognizerParams lh;
  lh.leftHanded = true;
  int rightModel = 0;
  for (const auto& e : replayEvents(rec("confidence2.json"), lh)) rightModel += e.type == EventType::Model && e.side == Side::Right;
  EXPECT_GT(rightModel, 100);
}

TEST(Recordings, CirclesAgainstTheServiceLabels) {
  // Recordings in which the service had gesture recognition on. The counts are the ones in
  // docs/gesture.md (per finger, one detection per service turn).
  std::vector<RecordingEval> evals;
  for (const char* name : {"Waiting-110fps.json", "confidence-demo.json", "confidence-demo-half-res.json",
                           "confidence-demo-quarter-res.json", "confidence-demo-eighth-res.json", "flapping.json",
                           "pinch.json", "rollAndPitchCropped.json", "test-paddle-rightwards.json", "three-claps.json",
                           "wave.json"}) {
    NEED(name);
    evals.push_back(evaluateRecording(rec(name), {}));
    EXPECT_TRUE(evals.back().labelled) << name;
  }
  CircleScore total;
  std::vector<const RecordingEval*> all;
  for (const auto& ev : evals) {
    total.add(ev.circles);
    all.push_back(&ev);
  }
  EXPECT_EQ(total.referenceTurns, 16);
  EXPECT_EQ(total.foundTurns, 13);
  EXPECT_EQ(total.truePositives, 13);
  EXPECT_EQ(total.falsePositives, 1);  // three-claps: the ring finger of the clapping hand
  EXPECT_GE(total.recall(), 0.8);
  EXPECT_GE(total.precision(), 0.8);
  // The recognizer's thresholds are the ones the documented selection picks on these recordings.
  CircleParams defaults;
  CircleThresholds chosen = selectCircleThresholds(all);
  EXPECT_NEAR(chosen.minAlignment, defaults.minAlignment, 1e-9);
  EXPECT_NEAR(chosen.maxPalmSwingDeg, defaults.maxPalmSwingDeg, 1e-9);
  // Chosen without the held-out session (the four confidence-demo files are one take), the
  // thresholds still give 12 of 16 turns with 1 false positive.
  CircleScore loso;
  auto held = leaveOneSessionOut(evals);
  EXPECT_EQ(held.size(), 8u);
  for (const auto& h : held) loso.add(h.test);
  EXPECT_EQ(loso.foundTurns, 12);
  EXPECT_EQ(loso.falsePositives, 1);
}

TEST(Recordings, FewCirclesOnRecordingsWithoutCircling) {
  // Any finger, not only the lens hand's index: the detector itself rarely fires where nobody
  // circled (these recordings were not used to choose its thresholds). Before the pointing and
  // palm criteria: 3, 8, 0, 0, 0.
  int detections = 0, candidates = 0;
  for (const char* name : {"HandSplay-110fps.json", "grab.json", "gun.json", "wave.json", "brian.json"}) {
    NEED(name);
    RecordingEval ev = evaluateRecording(rec(name), {});
    detections += int(ev.detections.size());
    candidates += int(ev.candidates.size());
  }
  EXPECT_EQ(candidates, 11);
  EXPECT_LE(detections, 2);
}
