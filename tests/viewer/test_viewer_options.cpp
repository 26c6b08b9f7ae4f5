// Viewer options and the ViewState -> renderer mapping (no window needed).
#include <gtest/gtest.h>

#include <cmath>

#include "app/controller/view_mapping.hpp"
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
                  "--lens", "160,360,48", "--layer", "bone", "--hide-ui", "--replay-speed", "4", "--frame", "2",
                  "--leap-url", "off", "--clip-drag", "12,-30"});
  ASSERT_TRUE(o);
  EXPECT_EQ(o->input, "head.nii.gz");
  EXPECT_EQ(o->width, 640);
  EXPECT_EQ(o->height, 480);
  EXPECT_EQ(o->exitAfterFrames, 12);
  EXPECT_EQ(o->screenshot, "s.png");
  ASSERT_EQ(o->lens.size(), 3u);
  EXPECT_DOUBLE_EQ(o->lens[0], 160);  // pixels, as `layerlens render --lens`
  EXPECT_DOUBLE_EQ(o->lens[2], 48);
  EXPECT_EQ(o->read.frame, 2);
  EXPECT_EQ(o->leapUrl, "off");
  EXPECT_EQ(o->layer, "bone");
  EXPECT_TRUE(o->hideUi);
  EXPECT_DOUBLE_EQ(o->replaySpeed, 4);
  ASSERT_EQ(o->clipDrag.size(), 2u);
  EXPECT_DOUBLE_EQ(o->clipDrag[1], -30);
}

// --isa is resolved at start-up (render/cpu/isa.hpp), so a bad one is an InputError there and
// not on the render thread.
TEST(ViewerOptions, IsaIsResolvedAtStartUp) {
  auto o = parse({"head.nii.gz", "--isa", "scalar"});
  ASSERT_TRUE(o);
  EXPECT_EQ(o->isa, render::SimdLevel::Scalar);
  EXPECT_THROW(parse({"head.nii.gz", "--isa", "sse4"}), InputError);
}

TEST(ViewerOptions, BadInputIsAnInputError) {
  EXPECT_THROW(parse({}), InputError);                            // PATH missing
  EXPECT_THROW(parse({"x", "--size", "640y"}), InputError);       // not WxH or N
  EXPECT_THROW(parse({"x", "--size", "10x10"}), InputError);      // too small
  EXPECT_THROW(parse({"x", "--lens", "-2,5,10"}), InputError);    // centre left of the view
  EXPECT_THROW(parse({"x", "--lens", "2,5"}), InputError);        // X,Y,R
  EXPECT_THROW(parse({"x", "--frame", "-1"}), InputError);
  EXPECT_THROW(parse({"x", "--clip-drag", "4"}), InputError);     // DX,DY
  EXPECT_THROW(parse({"x", "--clip-drag", "4,up"}), InputError);
  EXPECT_THROW(parse({"x", "--leap", "ws://x"}), InputError);     // the option is --leap-url
  EXPECT_THROW(parse({"x", "--exit-after-frames", "-1"}), InputError);
  EXPECT_THROW(parse({"x", "--replay", "/no/such/file.json"}), InputError);
  EXPECT_FALSE(parse({"--help"}));  // help printed, nothing to run
  auto sq = parse({"x", "--size", "640"});                         // N: N x N, as every --size
  ASSERT_TRUE(sq);
  EXPECT_EQ(sq->height, 640);
}

TEST(ViewMapping, LensesInPixelsOfTheRenderView) {
  ViewState v;
  v.lenses[0].x = 0.25;
  v.lenses[0].y = 0.5;
  v.lenses[0].radius = 0.1;     // of the shorter side (200 px)
  v.lenses[0].softBorder = 0.2;  // of the radius
  v.lenses[0].layer = 7;         // clamped to the bands
  v.lenses[0].mode = LensMode::CutAway;
  LensState off = v.lenses[0];
  off.enabled = false;
  v.lenses.push_back(off);
  Box b{{-50, -60, -70}, {50, 60, 70}};
  RenderView rv = renderViewFor(v, b, 400, 200, render::Projection::Perspective, 3);
  ASSERT_EQ(rv.lenses.count, 1);  // the disabled lens is not rendered
  const Lens& l = rv.lenses.lenses[0];
  EXPECT_FLOAT_EQ(l.cx, 100.f);
  EXPECT_FLOAT_EQ(l.cy, 100.f);
  EXPECT_FLOAT_EQ(l.radius, 20.f);
  EXPECT_FLOAT_EQ(l.soft, 4.f);
  EXPECT_EQ(l.band, 2);
  EXPECT_EQ(l.mode, ll::LensMode::Cutaway);
  EXPECT_EQ(rv.camera.width, 400);
  EXPECT_EQ(rv.camera.height, 200);
}

TEST(ViewMapping, CameraLooksAtTheFaceAndFramesTheVolume) {
  ViewState v;
  Box b{{-50, -60, -70}, {50, 60, 70}};
  RenderView rv = renderViewFor(v, b, 300, 300, render::Projection::Perspective, 3);
  // Anterior view (DESIGN: world RAS+): looking posterior (-y), up superior, right = patient left.
  EXPECT_NEAR(rv.camera.forward.y, -1.f, 1e-6);
  EXPECT_NEAR(rv.camera.up.z, 1.f, 1e-6);
  EXPECT_NEAR(rv.camera.right.x, -1.f, 1e-6);
  // The bounding sphere's silhouette fills the vertical field of view at zoom 1.
  double d = length(Vec3(rv.camera.position) - b.center());
  double radius = 0.5 * length(b.size());
  EXPECT_NEAR(std::asin(radius / d), std::atan(double(rv.camera.tanHalfFovY)), 1e-5);
  // A model rotation pivots about the volume centre.
  v.model.rotation = Quat::fromAxisAngle(Vec3{0, 0, 1}, 0.7);
  v.model.translation = Vec3{1, 2, 3};
  rv = renderViewFor(v, b, 300, 300, render::Projection::Perspective, 3);
  Vec3 c = rv.worldFromModel.transformPoint(b.center());
  EXPECT_NEAR(c.x, 1, 1e-9);
  EXPECT_NEAR(c.y, 2, 1e-9);
  EXPECT_NEAR(c.z, 3, 1e-9);
}

}  // namespace
}  // namespace ll::app
