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
  // docs/gesture.md; see there why precision is far below recall.
  int tp = 0, fp = 0, refs = 0, hit = 0;
  for (const char* name : {"Waiting-110fps.json", "confidence-demo.json", "confidence-demo-half-res.json",
                           "confidence-demo-quarter-res.json", "confidence-demo-eighth-res.json", "flapping.json",
                           "pinch.json", "rollAndPitchCropped.json", "test-paddle-rightwards.json", "three-claps.json",
                           "wave.json"}) {
    NEED(name);
    RecordingEval ev = evaluateRecording(rec(name), {});
    EXPECT_TRUE(ev.labelled) << name;
    tp += ev.truePositives;
    fp += ev.falsePositives;
    refs += int(ev.references.size());
    hit += ev.matchedReferences;
  }
  ASSERT_GT(refs, 8);
  double recall = double(hit) / refs, precision = double(tp) / (tp + fp);
  EXPECT_GE(recall, 0.8) << hit << "/" << refs;
  EXPECT_GE(precision, 0.2) << tp << "/" << (tp + fp);
}
