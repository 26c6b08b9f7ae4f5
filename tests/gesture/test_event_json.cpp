// The JSON lines of `layerlens gesture replay`: every event type's fields, rounded to 6 decimals.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "gesture/event_json.hpp"
#include "gesture/live_recording.hpp"

using namespace ll;
using namespace ll::gesture;

TEST(EventJson, FieldsPerEventType) {
  GestureEvent e;
  e.type = EventType::Layer;
  e.t = 1.23456789;
  e.side = Side::Right;
  e.handId = 7;
  e.layerStep = -1;
  e.circle.radius = 12.5;
  e.circle.turns = 1.0000004;
  e.circle.t0 = 0.5;
  e.circle.t1 = 1.25;
  auto j = eventToJson(e);
  EXPECT_EQ(j["t"].get<double>(), 1.234568);
  EXPECT_EQ(j["type"], eventTypeName(EventType::Layer));
  EXPECT_EQ(j["hand"], 7);
  EXPECT_EQ(j["step"], -1);
  EXPECT_EQ(j["direction"], "counterclockwise");
  EXPECT_EQ(j["radius_mm"].get<double>(), 12.5);
  EXPECT_EQ(j["turns"].get<double>(), 1.0);
  EXPECT_EQ(j["duration_s"].get<double>(), 0.75);
  EXPECT_FALSE(j.contains("pose"));

  GestureEvent l;
  l.type = EventType::Lens;
  l.lensX = 0.25, l.lensY = 0.75, l.lensRadius = 0.1;
  j = eventToJson(l);
  EXPECT_EQ(j["x"].get<double>(), 0.25);
  EXPECT_EQ(j["y"].get<double>(), 0.75);
  EXPECT_EQ(j["radius"].get<double>(), 0.1);

  GestureEvent m;
  m.type = EventType::Model;
  m.translation = Vec3(1, -2, 3.0000001);
  j = eventToJson(m);
  EXPECT_EQ(j["angle_deg"].get<double>(), 0.0);  // identity rotation
  EXPECT_EQ(j["rotation"][0].get<double>(), 1.0);
  EXPECT_EQ(j["translation_mm"][2].get<double>(), 3.0);

  GestureEvent c;
  c.type = EventType::Clutch;
  c.engaged = true;
  EXPECT_EQ(eventToJson(c)["engaged"], true);
}

TEST(EventJson, LiveRecordingRejectsANonPositiveDuration) {
  const auto path = std::filesystem::temp_directory_path() / "ll_never_written.jsonl";
  EXPECT_THROW(recordLiveSession("ws://127.0.0.1:1/v6.json", path, 0.0), InputError);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(EvaluationSummary, SumsLabelledAndCountsUnlabelledDetections) {
  RecordingEval a, b, c;
  a.name = "a", b.name = "b", c.name = "c";
  a.labelled = c.labelled = true;
  a.circles.truePositives = 2, a.circles.falsePositives = 1, a.circles.referenceTurns = 3,
  a.circles.foundTurns = 2;
  c.circles.truePositives = 1, c.circles.referenceTurns = 1, c.circles.foundTurns = 1;
  a.handCircles.truePositives = 1, a.handCircles.referenceTurns = 2, a.handCircles.foundTurns = 1;
  b.detections.resize(2);       // no labels: its detections are only counted
  b.circles.truePositives = 5;  // ignored: not labelled
  const EvaluationSummary s = summarizeEvaluations({a, b, c});
  EXPECT_EQ(s.total.truePositives, 3);
  EXPECT_EQ(s.total.falsePositives, 1);
  EXPECT_EQ(s.total.referenceTurns, 4);
  EXPECT_DOUBLE_EQ(s.total.precision(), 0.75);
  EXPECT_DOUBLE_EQ(s.total.recall(), 0.75);
  EXPECT_EQ(s.hand.truePositives, 1);
  EXPECT_EQ(s.unlabelledDetections, 2);
  int turns = 0;
  for (const auto& h : s.sessions) turns += h.test.referenceTurns;
  EXPECT_EQ(s.loso.referenceTurns, turns);
}
