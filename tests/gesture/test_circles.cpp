// Circle detector on synthetic fingertip paths: full turns in both senses and planes are found;
// wobble, swipes, tiny loops and too-slow loops are not; nor loops drawn with the finger lying in
// the circle's plane or while the palm turns.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "gesture/circle_detector.hpp"

using namespace ll;
using namespace ll::gesture;

namespace {

struct Run {
  std::vector<Circle> circles;
};

using VecFn = std::function<Vec3(double)>;

// Samples path(t) at `hz` for `seconds`, with optional tracking noise (mm), and optionally the
// finger direction and palm normal.
Run run(const VecFn& path, double seconds, double hz = 100, double noise = 0, CircleParams p = {}, const VecFn& dir = {},
        const VecFn& palm = {}) {
  CircleDetector d(p);
  Run r;
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0, noise > 0 ? noise : 1);
  for (int i = 0; i <= int(seconds * hz); ++i) {
    double t = i / hz;
    Vec3 q = path(t);
    if (noise > 0) q = q + Vec3{n(rng), n(rng), n(rng)} * 1.0;
    if (auto c = d.update(t, q, dir ? dir(t) : Vec3{}, palm ? palm(t) : Vec3{})) r.circles.push_back(*c);
  }
  return r;
}

// A circle of radius r (mm) in the screen-facing plane (x right, y up), `turnsPerSecond` > 0 =
// counter-clockwise as the user sees it.
std::function<Vec3(double)> screenCircle(double r, double turnsPerSecond) {
  return [=](double t) {
    double a = 2 * M_PI * turnsPerSecond * t;
    return Vec3{r * std::cos(a), 200 + r * std::sin(a), 20};
  };
}

}  // namespace

TEST(CircleDetector, FullTurnsBothWays) {
  auto cw = run(screenCircle(20, -1.5), 2.05);
  ASSERT_EQ(cw.circles.size(), 3u);  // 3.07 turns -> three complete circles
  for (const auto& c : cw.circles) {
    EXPECT_EQ(c.clockwise, 1);
    EXPECT_NEAR(c.radius, 20, 0.5);
    EXPECT_GE(c.turns, 1.0);
    EXPECT_LT(c.turns, 1.1);
    EXPECT_NEAR(c.t1 - c.t0, 1 / 1.5, 0.05);
    EXPECT_NEAR(c.center.y, 200, 0.5);
  }
  EXPECT_NEAR(cw.circles[0].t1, 1 / 1.5, 0.02);  // reported as soon as the turn is complete
  auto ccw = run(screenCircle(15, 2), 1.1, 110, 0.3);
  ASSERT_EQ(ccw.circles.size(), 2u);
  EXPECT_EQ(ccw.circles[0].clockwise, -1);
  // A circle in the horizontal plane, clockwise seen from above.
  auto flat = run([](double t) { double a = -2 * M_PI * t; return Vec3{25 * std::cos(a), 180, -25 * std::sin(a)}; }, 1.05);
  ASSERT_EQ(flat.circles.size(), 1u);
  EXPECT_EQ(flat.circles[0].clockwise, 1);
  EXPECT_GT(std::fabs(flat.circles[0].normal.y), 0.99);
}

TEST(CircleDetector, RejectsWobbleSwipesAndNoise) {
  // Back-and-forth along a 120-degree arc, 3 Hz, 2 s: lots of turning, no net sweep.
  auto wobble = run([](double t) { double a = (M_PI / 3) * std::sin(2 * M_PI * 3 * t); return Vec3{20 * std::cos(a), 200 + 20 * std::sin(a), 0}; }, 2.0);
  EXPECT_TRUE(wobble.circles.empty());
  // Swipes left-right with noise.
  auto swipe = run([](double t) { return Vec3{80 * std::sin(2 * M_PI * 1.2 * t), 200, 0}; }, 3.0, 100, 0.5);
  EXPECT_TRUE(swipe.circles.empty());
  // A finger held still with 0.5 mm tracking noise.
  auto still = run([](double) { return Vec3{0, 200, 0}; }, 3.0, 110, 0.5);
  EXPECT_TRUE(still.circles.empty());
  // Too small (3 mm) and too slow (one turn in 2 s > maxSeconds).
  EXPECT_TRUE(run(screenCircle(3, 2), 2.0).circles.empty());
  EXPECT_TRUE(run(screenCircle(30, 0.5), 3.0).circles.empty());
  // A 3/4 turn is not a circle.
  EXPECT_TRUE(run(screenCircle(20, 1.0), 0.75).circles.empty());
}

TEST(CircleDetector, FingerAlongTheAxisAndSteadyPalm) {
  auto down = [](double) { return Vec3{0, -1, 0}; };  // palm normal of a hand held flat
  // The finger tilted by `deg` from the screen normal (-z) towards +y.
  auto tilted = [](double deg) {
    double a = deg * M_PI / 180;
    return [a](double) { return Vec3{0, std::sin(a), -std::cos(a)}; };
  };
  auto pointing = run(screenCircle(20, 1.5), 1.4, 100, 0, {}, tilted(0), down);
  ASSERT_EQ(pointing.circles.size(), 2u);
  EXPECT_GT(pointing.circles[0].alignment, 0.999);
  EXPECT_LT(pointing.circles[0].palmSwingDeg, 1e-6);
  EXPECT_EQ(run(screenCircle(20, 1.5), 1.4, 100, 0, {}, tilted(20), down).circles.size(), 2u);  // cos 20 = 0.94
  EXPECT_TRUE(run(screenCircle(20, 1.5), 1.4, 100, 0, {}, tilted(35), down).circles.empty());   // cos 35 = 0.82
  EXPECT_TRUE(run(screenCircle(20, 1.5), 1.4, 100, 0, {}, tilted(90), down).circles.empty());   // in the plane
  // The palm rocking about the z axis with amplitude A: rms swing A / sqrt 2.
  auto rocking = [](double amplitudeDeg) {
    return [amplitudeDeg](double t) {
      double a = amplitudeDeg * M_PI / 180 * std::sin(2 * M_PI * 1.5 * t);
      return Vec3{std::sin(a), -std::cos(a), 0};
    };
  };
  auto gentle = run(screenCircle(20, 1.5), 1.4, 100, 0, {}, tilted(0), rocking(10));
  ASSERT_EQ(gentle.circles.size(), 2u);
  EXPECT_NEAR(gentle.circles[0].palmSwingDeg, 10 / std::sqrt(2.0), 0.5);
  EXPECT_TRUE(run(screenCircle(20, 1.5), 1.4, 100, 0, {}, tilted(0), rocking(30)).circles.empty());  // 21 deg rms
  // A rejected turn is used up: the finger lies in the plane for the first turn and points along
  // the axis from then on; only the second turn is reported, drawn after the first.
  auto late = run(screenCircle(20, 1.5), 1.4, 100, 0, {}, [](double t) { return t < 0.7 ? Vec3{0, 1, 0} : Vec3{0, 0, -1}; }, down);
  ASSERT_EQ(late.circles.size(), 1u);
  EXPECT_GT(late.circles[0].t0, 0.6);
}
