// One-Euro filter, quaternions and poses: analytic cases.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "gesture/one_euro.hpp"
#include "gesture/pose.hpp"
#include "gesture/quat.hpp"
#include "gesture/recognizer.hpp"

using namespace ll;
using namespace ll::gesture;

TEST(OneEuro, ConstantStaysAndNoiseShrinks) {
  OneEuro f({1.0, 0.0, 1.0});
  for (int i = 0; i < 100; ++i) EXPECT_DOUBLE_EQ(f.filter(3.5, i * 0.01), 3.5);
  // White noise of sigma 1 at 100 Hz through a 1 Hz low-pass: sigma_out ~ sqrt(alpha/(2-alpha)).
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0, 1);
  OneEuro g({1.0, 0.0, 1.0});
  double s2 = 0;
  int k = 0;
  for (int i = 0; i < 5000; ++i) {
    double y = g.filter(n(rng), i * 0.01);
    if (i > 100) { s2 += y * y; ++k; }
  }
  double alpha = 1 / (1 + 1 / (2 * M_PI * 1.0) / 0.01);
  EXPECT_NEAR(std::sqrt(s2 / k), std::sqrt(alpha / (2 - alpha)), 0.03);
}

TEST(OneEuro, SpeedRaisesTheCutoff) {
  // A ramp of 500 units/s: with beta the lag shrinks.
  OneEuro slow({1.0, 0.0, 1.0}), fast({1.0, 0.05, 1.0});
  double ys = 0, yf = 0, x = 0;
  for (int i = 0; i < 200; ++i) {
    x = 500 * i * 0.01;
    ys = slow.filter(x, i * 0.01);
    yf = fast.filter(x, i * 0.01);
  }
  EXPECT_GT(x - ys, 50);      // ~ v * tau = 500 / (2 pi) = 80 at 1 Hz
  EXPECT_LT(x - yf, 0.25 * (x - ys));
}

TEST(Quat, BasisRoundTripAndDelta) {
  Quat q = Quat::fromAxisAngle({1, 2, 3}, 1.1);
  Quat r = Quat::fromBasis(q.rotate({1, 0, 0}), q.rotate({0, 1, 0}), q.rotate({0, 0, 1}));
  EXPECT_NEAR(std::fabs(q.w * r.w + q.x * r.x + q.y * r.y + q.z * r.z), 1.0, 1e-12);
  for (double a : {0.1, 2.0, 3.1}) {  // every branch of Shepperd's method
    for (Vec3 ax : {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}}) {
      Quat p = Quat::fromAxisAngle(ax, a);
      Quat s = Quat::fromBasis(p.rotate({1, 0, 0}), p.rotate({0, 1, 0}), p.rotate({0, 0, 1}));
      EXPECT_NEAR((s * p.conjugate()).angle(), 0.0, 1e-9);
    }
  }
  // The palm turned 30 degrees about +y: the basis delta says so.
  Quat turn = Quat::fromAxisAngle({0, 1, 0}, M_PI / 6);
  Vec3 n{0, -1, 0}, d{0, 0, -1};
  Quat a = palmRotation(n, d), b = palmRotation(turn.rotate(n), turn.rotate(d));
  Quat delta = b * a.conjugate();
  EXPECT_NEAR(delta.angle(), M_PI / 6, 1e-9);
  EXPECT_NEAR(delta.axis().y, 1.0, 1e-9);
  EXPECT_NEAR(slerp(Quat{}, turn, 0.5).angle(), M_PI / 12, 1e-9);
}

namespace {
Hand hand(bool t, bool i, bool m, bool r, bool p, double grab) {
  Hand h;
  h.grabStrength = grab;
  bool e[5] = {t, i, m, r, p};
  for (int k = 0; k < 5; ++k) {
    Finger f;
    f.type = FingerType(k);
    f.extended = e[k];
    h.fingers.push_back(f);
  }
  return h;
}
}  // namespace

TEST(Pose, RawPosesAndHysteresis) {
  EXPECT_EQ(rawPose(hand(true, true, true, true, true, 0), Pose::None), Pose::Open);
  EXPECT_EQ(rawPose(hand(false, true, true, true, true, 0), Pose::None), Pose::Open);
  EXPECT_EQ(rawPose(hand(true, true, false, false, false, 0), Pose::None), Pose::Point);
  EXPECT_EQ(rawPose(hand(false, false, false, false, false, 1), Pose::None), Pose::Fist);
  EXPECT_EQ(rawPose(hand(false, true, true, false, false, 0), Pose::None), Pose::Other);
  // grab 0.7: not yet a fist, but still one once closed (threshold band 0.6 .. 0.8).
  EXPECT_NE(rawPose(hand(true, true, true, true, true, 0.7), Pose::Open), Pose::Fist);
  EXPECT_EQ(rawPose(hand(false, false, true, true, true, 0.7), Pose::Fist), Pose::Fist);
  // Temporal hysteresis: a 30 ms blip of "point" does not change an open hand.
  PoseTracker tr;
  Hand open = hand(true, true, true, true, true, 0), point = hand(true, true, false, false, false, 0);
  double t = 0;
  for (int i = 0; i < 10; ++i, t += 0.01) EXPECT_EQ(tr.update(open, t), Pose::Open);
  for (int i = 0; i < 3; ++i, t += 0.01) EXPECT_EQ(tr.update(point, t), Pose::Open);
  for (int i = 0; i < 10; ++i, t += 0.01) tr.update(open, t);
  EXPECT_EQ(tr.pose(), Pose::Open);
  for (int i = 0; i < 10; ++i, t += 0.01) tr.update(point, t);
  EXPECT_EQ(tr.pose(), Pose::Point);
}
