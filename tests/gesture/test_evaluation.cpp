// Matching our circles with the service's: one detection per reference turn, same hand and
// finger, overlap in time; duplicates are false positives, circles below the counting thresholds
// neither count nor penalize.
#include <gtest/gtest.h>

#include "gesture/evaluation.hpp"

using namespace ll::gesture;

namespace {

CircleLabel label(int finger, double t0, double t1, double progress = 1.0) {
  CircleLabel c;
  c.handId = finger / 10;
  c.fingerId = finger;
  c.t0 = t0;
  c.t1 = t1;
  c.progress = progress;
  return c;
}

}  // namespace

TEST(CircleMatching, OneDetectionPerTurn) {
  // A service circle of progress 3.4 is three turns: three detections match it, a fourth is a
  // false positive (a layer step too many).
  std::vector<CircleLabel> refs{label(11, 1.0, 3.0, 3.4)};
  std::vector<CircleLabel> dets{label(11, 0.5, 1.2), label(11, 1.2, 1.9), label(11, 1.9, 2.6), label(11, 2.6, 3.0)};
  CircleScore s = matchCircles(dets, refs, {}, 0.1);
  EXPECT_EQ(s.referenceTurns, 3);
  EXPECT_EQ(s.truePositives, 3);
  EXPECT_EQ(s.falsePositives, 1);
  EXPECT_EQ(s.status[3], MatchStatus::FalsePositive);
  EXPECT_EQ(s.foundTurns, 3);
  EXPECT_DOUBLE_EQ(s.precision(), 0.75);
  EXPECT_DOUBLE_EQ(s.recall(), 1.0);
}

TEST(CircleMatching, FingerTimeAndDontCare) {
  std::vector<CircleLabel> refs{label(11, 1.0, 1.3), label(24, 5.0, 5.2)};
  std::vector<CircleLabel> dontCare{label(12, 2.0, 2.2, 0.9)};
  std::vector<CircleLabel> dets{
      label(11, 0.3, 0.95),  // ends 50 ms before the service's first report: within the 0.1 s slack
      label(12, 0.3, 0.95),  // same hand, other finger: the service did not label it
      label(12, 1.6, 2.05),  // overlaps only an uncounted reference: ignored
      label(24, 6.0, 6.5),   // right finger, too late
  };
  CircleScore s = matchCircles(dets, refs, dontCare, 0.1);
  EXPECT_EQ(s.status[0], MatchStatus::TruePositive);
  EXPECT_EQ(s.status[1], MatchStatus::FalsePositive);
  EXPECT_EQ(s.status[2], MatchStatus::Ignored);
  EXPECT_EQ(s.status[3], MatchStatus::FalsePositive);
  EXPECT_EQ(s.foundTurns, 1);
  EXPECT_EQ(s.referenceTurns, 2);
  EXPECT_EQ(s.ignored, 1);
}
