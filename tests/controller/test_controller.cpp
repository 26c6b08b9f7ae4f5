// Controller: gesture events, mouse and keys -> ViewState; the camera and model matrices a
// renderer takes; replaySession on a real recording.
#include <gtest/gtest.h>

#include <cmath>

#include "app/controller/controller.hpp"
#include "app/controller/replay_session.hpp"
#include "core/error.hpp"
#include "support/test_data.hpp"

using namespace ll;
using namespace ll::app;
using ll::gesture::EventType;
using ll::gesture::GestureEvent;

TEST(Controller, LayersWrapAndReset) {
  Controller c;
  c.setLayerCount(3);
  c.keyDown(']');
  c.keyDown(']');
  EXPECT_EQ(c.state().layer, 2);
  c.keyDown(']');
  EXPECT_EQ(c.state().layer, 0);  // wraps
  c.keyDown('[');
  EXPECT_EQ(c.state().layer, 2);
  EXPECT_EQ(c.state().lenses[0].layer, 2);
  GestureEvent e;
  e.type = EventType::Layer;
  e.layerStep = +1;
  c.apply(e);
  EXPECT_EQ(c.state().layer, 0);
  c.wheel(3);
  c.keyDown('r');
  EXPECT_EQ(c.state().layer, 0);
  EXPECT_DOUBLE_EQ(c.state().camera.zoom, 1.0);
  EXPECT_EQ(c.state().layerCount, 3);
}

TEST(Controller, HandRotationIsAppliedInViewSpace) {
  ControllerParams wide;  // one large turn, beyond the per-event bound a live hand gets
  wide.maxRotationPerEventDeg = 180;
  Controller c(wide);
  // Palm turned 90 degrees about the view's up axis (leap +y). With the default camera (looking
  // at the face from anterior, up = superior), view up is world +z.
  GestureEvent e;
  e.type = EventType::Model;
  e.rotation = gesture::Quat::fromAxisAngle({0, 1, 0}, M_PI / 2);
  e.translation = {10, 0, 0};  // 10 mm to the viewer's right = patient's right-to-left = world -x
  c.apply(e);
  Vec3 x = c.state().model.rotation.rotate({1, 0, 0});
  // Turning about world +z by 90 degrees maps +x to +y.
  EXPECT_NEAR(x.x, 0, 1e-9);
  EXPECT_NEAR(x.y, 1, 1e-9);
  EXPECT_NEAR(c.state().model.translation.x, -10, 1e-9);
  // After the camera orbits 90 degrees, the same hand motion turns about the same world axis
  // (up stays up) but moves along another world axis.
  Controller d(wide);
  d.state().camera.azimuthDeg = 90;
  d.apply(e);
  EXPECT_NEAR(d.state().model.rotation.rotate({1, 0, 0}).y, 1, 1e-9);
  EXPECT_NEAR(std::fabs(d.state().model.translation.y), 10, 1e-9);
}

TEST(Controller, LensFromGesturesMouseAndWheel) {
  Controller c;
  GestureEvent e;
  e.type = EventType::Lens;
  e.lensX = 0.25;
  e.lensY = 0.75;
  e.lensRadius = 0.1;
  c.apply(e);
  EXPECT_DOUBLE_EQ(c.state().lenses[0].x, 0.25);
  EXPECT_DOUBLE_EQ(c.state().lenses[0].radius, 0.1);
  c.mouseMove(0.9, 0.1);
  EXPECT_DOUBLE_EQ(c.state().lenses[0].x, 0.25);  // not following
  c.keyDown('l');
  c.mouseMove(0.9, 0.1);
  c.keyUp('l');
  c.mouseMove(0.2, 0.2);
  EXPECT_DOUBLE_EQ(c.state().lenses[0].x, 0.9);
  EXPECT_DOUBLE_EQ(c.state().lenses[0].y, 0.1);
  c.keyDown('L');  // toggle
  c.mouseMove(0.3, 0.4);
  EXPECT_DOUBLE_EQ(c.state().lenses[0].x, 0.3);
  c.wheel(2, Modifiers{false, true, false});
  EXPECT_NEAR(c.state().lenses[0].radius, 0.1 * 1.21, 1e-12);
  c.wheel(2);
  EXPECT_NEAR(c.state().camera.zoom, 1.21, 1e-12);
  c.keyDown('m');
  EXPECT_EQ(c.state().lenses[0].mode, LensMode::CutAway);
  c.keyDown('n');
  EXPECT_EQ(c.state().lenses.size(), 2u);
  EXPECT_EQ(c.state().activeLens, 1);
  c.keyDown('x');
  EXPECT_EQ(c.state().lenses.size(), 1u);
}

TEST(Controller, TrackballDragAndPan) {
  Controller c;
  c.setViewport(512, 512);
  c.mouseDown(MouseButton::Left, 0.5, 0.5);
  c.mouseMove(0.6, 0.5);
  c.mouseUp(MouseButton::Left);
  // A horizontal drag turns about the view's up axis = world +z by asin(0.2).
  auto q = c.state().model.rotation;
  EXPECT_NEAR(q.angle(), std::asin(0.2), 1e-9);
  EXPECT_NEAR(std::fabs(q.axis().z), 1, 1e-9);
  c.mouseDown(MouseButton::Right, 0.5, 0.5);
  c.mouseMove(0.6, 0.4);
  EXPECT_NEAR(c.state().camera.panX, 20, 1e-9);
  EXPECT_NEAR(c.state().camera.panY, 20, 1e-9);
}

TEST(ViewState, CameraAndModelMatrices) {
  Box b{{-100, -120, -90}, {100, 120, 90}};
  CameraState cam;
  CameraPose p = cameraPose(cam, b);
  double r = 0.5 * length(b.size());
  double dist = r / std::sin(15 * M_PI / 180);
  EXPECT_NEAR(p.eye.y, dist, 1e-9);  // in front of the face
  EXPECT_NEAR(p.up.z, 1, 1e-12);
  Vec3 t = p.viewFromWorld.transformPoint(p.target);
  EXPECT_NEAR(t.z, -dist, 1e-9);
  EXPECT_NEAR(t.x, 0, 1e-9);
  Vec3 right = p.viewFromWorld.transformVector({-1, 0, 0});  // patient's right is on screen left
  EXPECT_NEAR(right.x, 1, 1e-12);
  cam.zoom = 2;
  EXPECT_NEAR(length(cameraPose(cam, b).eye - p.target), dist / 2, 1e-9);
  ModelPose m;
  m.rotation = gesture::Quat::fromAxisAngle({0, 0, 1}, 0.7);
  m.translation = {5, 0, 0};
  Vec3 c{10, 20, 30};
  Mat4 w = worldFromVolume(m, c);
  Vec3 cc = w.transformPoint(c);
  EXPECT_NEAR(cc.x, 15, 1e-9);
  EXPECT_NEAR(cc.y, 20, 1e-9);
}

TEST(ReplaySession, RealTwoHandRecording) {
  auto path = ll::test::dataPath("leap/confidence2.json");
  LL_REQUIRE_DATA(path);
  gesture::Recording rec = gesture::readRecording(path);
  std::vector<ViewState> states = replaySession(rec, 12);
  ASSERT_EQ(states.size(), 12u);
  EXPECT_NEAR(states.front().model.rotation.angle(), 0, 0.05);
  EXPECT_GT(states.back().model.rotation.angle(), 0.1);
  double lensTravel = 0;
  for (std::size_t i = 1; i < states.size(); ++i)
    lensTravel += std::hypot(states[i].lenses[0].x - states[i - 1].lenses[0].x, states[i].lenses[0].y - states[i - 1].lenses[0].y);
  EXPECT_GT(lensTravel, 0.02);
  // Deterministic: the same session gives the same movie.
  auto again = replaySession(rec, 12);
  EXPECT_DOUBLE_EQ(again.back().model.rotation.w, states.back().model.rotation.w);
  EXPECT_THROW(replaySession(rec, 0), ll::InputError);
}

// What one gesture event may do to the view: no NaN gets in, a model event moves the pose by at
// most the per-event bounds (the direction kept), a lens event stays on the screen.
TEST(Controller, GestureEventsAreBoundedAndNaNIsIgnored) {
  Controller c;
  const ControllerParams p;
  GestureEvent e;
  e.type = EventType::Model;
  e.rotation = gesture::Quat::fromAxisAngle({0, 1, 0}, 2.0);  // 115 degrees in one frame
  e.translation = {0, 1e9, 0};
  c.apply(e);
  EXPECT_NEAR(c.state().model.rotation.angle() * 180 / M_PI, p.maxRotationPerEventDeg, 1e-9);
  EXPECT_NEAR(length(c.state().model.translation), p.maxTranslationPerEventMm, 1e-6);
  EXPECT_NEAR(c.state().model.translation.z, p.maxTranslationPerEventMm, 1e-6);  // view up = world +z
  EXPECT_EQ(c.counters().clamped, 1);
  const ModelPose before = c.state().model;
  e.translation = {std::nan(""), 0, 0};
  c.apply(e);
  e.translation = {};
  e.rotation = {std::nan(""), 0, 0, 0};
  c.apply(e);
  EXPECT_EQ(c.counters().ignored, 2);
  EXPECT_EQ(c.state().model.translation.z, before.translation.z);
  EXPECT_EQ(c.state().model.rotation.w, before.rotation.w);
  // Within the bounds: applied exactly, not counted.
  e.rotation = gesture::Quat::fromAxisAngle({1, 0, 0}, 0.1);
  e.translation = {5, 0, 0};
  c.apply(e);
  EXPECT_EQ(c.counters().clamped, 1);
  GestureEvent lens;
  lens.type = EventType::Lens;
  lens.lensX = 7;
  lens.lensY = -1;
  lens.lensRadius = 0.2;
  c.apply(lens);
  EXPECT_EQ(c.state().lenses[0].x, 1.0);
  EXPECT_EQ(c.state().lenses[0].y, 0.0);
  lens.lensRadius = std::nan("");
  c.apply(lens);
  EXPECT_EQ(c.counters().ignored, 3);
  EXPECT_EQ(c.state().lenses[0].radius, 0.2);
}
