// Viewer options and the view maths that need no window.
#include <gtest/gtest.h>

#include <cmath>

#include "app/viewer/core/view_pose.hpp"
#include "app/viewer/core/viewer_options.hpp"
#include "core/error.hpp"

namespace ll::app {
namespace {

std::optional<ViewerOptions> parse(std::vector<const char*> args) {
  args.insert(args.begin(), "layerlens-viewer");
  return parseViewerOptions(int(args.size()), args.data());
}

TEST(ViewerOptions, ParsesEverything) {
  auto o = parse({"head.nii.gz", "--size", "640x480", "--exit-after-frames", "12", "--screenshot", "s.png",
                  "--lens", "0.25,0.75,0.1", "--layer", "bone", "--hide-ui"});
  ASSERT_TRUE(o);
  EXPECT_EQ(o->input, "head.nii.gz");
  EXPECT_EQ(o->width, 640);
  EXPECT_EQ(o->height, 480);
  EXPECT_EQ(o->exitAfterFrames, 12);
  EXPECT_EQ(o->screenshot, "s.png");
  ASSERT_EQ(o->lens.size(), 3u);
  EXPECT_DOUBLE_EQ(o->lens[0], 0.25);
  EXPECT_DOUBLE_EQ(o->lens[2], 0.1);
  EXPECT_EQ(o->layer, "bone");
  EXPECT_TRUE(o->hideUi);
}

TEST(ViewerOptions, BadInputIsAnInputError) {
  EXPECT_THROW(parse({}), InputError);                                   // PATH missing
  EXPECT_THROW(parse({"x", "--size", "640"}), InputError);               // not WxH
  EXPECT_THROW(parse({"x", "--size", "10x10"}), InputError);             // too small
  EXPECT_THROW(parse({"x", "--lens", "2,0.5,0.1"}), InputError);         // centre outside [0,1]
  EXPECT_THROW(parse({"x", "--exit-after-frames", "-1"}), InputError);
  EXPECT_THROW(parse({"x", "--replay", "/no/such/file.json"}), InputError);
  EXPECT_FALSE(parse({"--help"}));  // help printed, nothing to run
}

TEST(ViewPose, AnteriorCameraFramesTheSphere) {
  auto c = anteriorCamera(Vec3{10, 20, 30}, 100, 400, 200, 1.0, render::Projection::Perspective);
  // right = forward x up; looking posterior with superior up puts patient-left (-x) on the right.
  EXPECT_FLOAT_EQ(c.forward.y, -1.f);
  EXPECT_FLOAT_EQ(c.up.z, 1.f);
  EXPECT_FLOAT_EQ(c.right.x, -1.f);
  // The sphere's silhouette half-angle equals the vertical half field of view (height is the short side).
  double d = length(Vec3(c.position) - Vec3{10, 20, 30});
  EXPECT_NEAR(std::asin(100 / d), std::atan(double(c.tanHalfFovY)), 1e-6);
}

TEST(ViewPose, TrackballDragRightTurnsTheFrontRight) {
  render::Camera c = anteriorCamera(Vec3{0, 0, 0}, 100, 200, 200, 1.0, render::Projection::Perspective);
  Mat4 r = trackballRotation(c, 10, 0, 200);  // 10 px of 200: 9 degrees
  Vec3 front = -Vec3(c.forward);                // the surface point facing the camera
  Vec3 moved = r.transformVector(front);
  EXPECT_GT(dot(moved, Vec3(c.right)), 0.1);
  EXPECT_NEAR(std::acos(dot(moved, front)), 3.14159265358979 * 10 / 200, 1e-9);
  // Drag up turns the front up.
  Mat4 u = trackballRotation(c, 0, -10, 200);
  EXPECT_GT(dot(u.transformVector(front), Vec3(c.up)), 0.1);
}

TEST(ViewPose, WorldFromModelRotatesAboutTheCentre) {
  ViewPose p;
  p.rotation = axisAngle(Vec3{0, 0, 1}, 1.0);
  p.shift = Vec3{1, 2, 3};
  Vec3 c{5, 6, 7};
  Vec3 q = worldFromModel(p, c).transformPoint(c);
  EXPECT_NEAR(q.x, 6, 1e-12);
  EXPECT_NEAR(q.y, 8, 1e-12);
  EXPECT_NEAR(q.z, 10, 1e-12);
}

}  // namespace
}  // namespace ll::app
