// Recognizer on synthetic hands: 6-DOF deltas with dead zone and clutch, lens mapping, layer
// circles, left-handed swap, one hand only.
#include <gtest/gtest.h>

#include <cmath>

#include "gesture/recognizer.hpp"

using namespace ll;
using namespace ll::gesture;

namespace {

Hand makeHand(Side side, int id, Vec3 palm, Quat orient, bool open, bool point = false) {
  Hand h;
  h.id = id;
  h.side = side;
  h.palmPosition = palm;
  h.palmNormal = orient.rotate({0, -1, 0});
  h.direction = orient.rotate({0, 0, -1});
  h.grabStrength = open || point ? 0 : 1;
  for (int k = 0; k < 5; ++k) {
    Finger f;
    f.id = id * 10 + k;
    f.type = FingerType(k);
    f.extended = open || (point && k <= 1);
    f.direction = h.direction;
    f.tipPosition = palm + h.direction * 80.0 + Vec3{double(k - 2) * 15, 0, 0};
    h.fingers.push_back(f);
  }
  return h;
}

HandFrame frame(double t, std::vector<Hand> hands) {
  HandFrame f;
  f.timestampUs = std::int64_t(std::llround(t * 1e6));
  f.hands = std::move(hands);
  return f;
}

struct Totals {
  Quat rotation;
  Vec3 translation;
  int model = 0, lens = 0, layer = 0, clutchOn = 0, clutchOff = 0;
  GestureEvent lastLens;
  std::vector<int> steps;
};

Totals sum(const std::vector<GestureEvent>& ev) {
  Totals t;
  for (const auto& e : ev) {
    if (e.type == EventType::Model) { t.rotation = e.rotation * t.rotation; t.translation = t.translation + e.translation; ++t.model; }
    if (e.type == EventType::Lens) { ++t.lens; t.lastLens = e; }
    if (e.type == EventType::Layer) { ++t.layer; t.steps.push_back(e.layerStep); }
    if (e.type == EventType::Clutch) (e.engaged ? t.clutchOn : t.clutchOff)++;
  }
  return t;
}

}  // namespace

TEST(Recognizer, OpenLeftHandTurnsAndMovesTheModel) {
  Recognizer r;
  std::vector<GestureEvent> ev;
  // 0.3 s still, then 1 s turning 40 degrees about +y and moving 60 mm right, then 0.6 s still.
  for (int i = 0; i <= 190; ++i) {
    double t = i * 0.01, a = std::clamp((t - 0.3) / 1.0, 0.0, 1.0);
    Quat q = Quat::fromAxisAngle({0, 1, 0}, a * 40 * M_PI / 180);
    r.update(frame(t, {makeHand(Side::Left, 1, Vec3{-100 + 60 * a, 200, 0}, q, true)}), ev);
  }
  Totals s = sum(ev);
  EXPECT_EQ(s.clutchOn, 1);
  EXPECT_GT(s.model, 50);
  // The filters settle in the last 0.6 s; the rubber-band dead zones keep back their width.
  double deadDeg = RecognizerParams{}.rotationDeadZoneRad * 180 / M_PI;
  EXPECT_NEAR(s.rotation.angle() * 180 / M_PI, 40 - deadDeg, 0.5);
  EXPECT_NEAR(s.rotation.axis().y, 1.0, 1e-3);
  EXPECT_NEAR(s.translation.x, 60 - RecognizerParams{}.translationDeadZoneMm, 0.5);
  EXPECT_NEAR(s.translation.y, 0, 0.1);
}

TEST(Recognizer, ClutchReleasesOnFistAndReengagesWithoutJump) {
  Recognizer r;
  std::vector<GestureEvent> ev;
  double t = 0;
  auto feed = [&](Vec3 palm, bool open, int n) {
    for (int i = 0; i < n; ++i, t += 0.01) r.update(frame(t, {makeHand(Side::Left, 1, palm, Quat{}, open)}), ev);
  };
  feed({0, 200, 0}, true, 30);
  feed({0, 200, 0}, false, 20);     // close the hand ...
  feed({100, 200, 0}, false, 50);   // ... move it 100 mm while closed: nothing reaches the model
  feed({100, 200, 0}, true, 100);   // open again at the new place
  Totals s = sum(ev);
  EXPECT_EQ(s.clutchOn, 2);
  EXPECT_EQ(s.clutchOff, 1);
  EXPECT_LT(length(s.translation), 1.0);
  // Losing the hand releases the clutch too.
  r.update(frame(t, {}), ev);
  EXPECT_EQ(sum(ev).clutchOff, 2);
}

TEST(Recognizer, RightPointMovesTheLensAndCirclesStepTheLayer) {
  RecognizerParams p;
  Recognizer r(p);
  std::vector<GestureEvent> ev;
  // Hold the index tip at the interaction box centre, then draw two clockwise circles.
  double t = 0;
  for (; t < 0.5; t += 0.01) {
    Hand h = makeHand(Side::Right, 2, {0, 200, 0}, Quat{}, false, true);
    h.fingers[1].tipPosition = {0, 200, 0};
    r.update(frame(t, {h}), ev);
  }
  Totals still = sum(ev);
  ASSERT_GT(still.lens, 0);
  EXPECT_NEAR(still.lastLens.lensX, 0.5, 1e-6);
  EXPECT_NEAR(still.lastLens.lensY, 0.5, 1e-6);
  EXPECT_NEAR(still.lastLens.lensRadius, (p.screen.minRadius + p.screen.maxRadius) / 2, 1e-6);
  double t0 = t;
  for (; t < t0 + 1.4; t += 0.01) {
    double a = 2 * M_PI * 1.5 * (t - t0);  // from the top towards the right: clockwise
    Hand h = makeHand(Side::Right, 2, {0, 150, 0}, Quat{}, false, true);
    h.fingers[1].tipPosition = {20 * std::sin(a), 200 + 20 * std::cos(a), 0};
    r.update(frame(t, {h}), ev);
  }
  Totals s = sum(ev);
  ASSERT_EQ(s.layer, 2);
  EXPECT_EQ(s.steps[0], +1);
  EXPECT_EQ(s.model, 0);  // one hand only: no model motion
  // Left-handed: the same right hand now drives the model, not the lens.
  p.leftHanded = true;
  Recognizer lh(p);
  std::vector<GestureEvent> ev2;
  for (double u = 0; u < 0.5; u += 0.01) lh.update(frame(u, {makeHand(Side::Right, 2, {u * 100, 200, 0}, Quat{}, true)}), ev2);
  Totals l = sum(ev2);
  EXPECT_EQ(l.lens, 0);
  EXPECT_GT(l.model, 10);
}

TEST(ScreenMapping, BoxCornersAndFixedBox) {
  ScreenMapping m;
  HandFrame f;
  f.hasInteractionBox = true;
  f.interactionBox = {{0, 200, 0}, {200, 100, 100}};
  auto a = m.map({-100, 250, -50}, &f);  // left, top, towards the screen
  EXPECT_DOUBLE_EQ(a.x, 0);
  EXPECT_DOUBLE_EQ(a.y, 0);
  EXPECT_DOUBLE_EQ(a.radius, m.maxRadius);
  auto b = m.map({500, 0, 90}, &f);  // clamped: right, bottom, near the user
  EXPECT_DOUBLE_EQ(b.x, 1);
  EXPECT_DOUBLE_EQ(b.y, 1);
  EXPECT_DOUBLE_EQ(b.radius, m.minRadius);
  auto c = m.map({0, 200, 0}, nullptr);  // no frame box: the fixed one
  EXPECT_DOUBLE_EQ(c.x, 0.5);
  EXPECT_DOUBLE_EQ(c.y, 0.5);
}
