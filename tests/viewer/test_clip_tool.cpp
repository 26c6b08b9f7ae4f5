// The clip tool's maths without a window: controls <-> kernel planes, a screen drag -> the
// plane's offset (the plane follows the mouse), a turn about the anchor, the outline.
#include <gtest/gtest.h>

#include <cmath>

#include "app/controller/view_mapping.hpp"
#include "app/viewer/core/clip_tool.hpp"
#include "render/kernel/lens_classifier.hpp"

namespace ll::app {
namespace {

const Box kBox{{-50, -60, -40}, {50, 60, 80}};  // an off-centre box: the centre is (0, 0, 20)

// An orthographic camera looking from +y (anterior) at the origin: 200 x 200 pixels over
// 200 mm, so one pixel is one mm; screen right is -x (the patient's left), screen up +z.
render::Camera orthoFromAnterior() {
  render::Camera c;
  c.projection = render::Projection::Orthographic;
  c.position = {0.f, 500.f, 0.f};
  c.forward = {0.f, -1.f, 0.f};
  c.up = {0.f, 0.f, 1.f};
  c.right = {-1.f, 0.f, 0.f};
  c.orthoHalfHeight = 100.f;
  c.width = c.height = 200;
  return c;
}

// The viewer's own perspective camera for a turned view and a turned head.
ClipDragView perspectiveView() {
  ViewState v;
  v.camera.azimuthDeg = 35;
  v.camera.elevationDeg = 20;
  v.model.rotation = gesture::Quat::fromAxisAngle(normalize(Vec3{0.3, 1, 0.2}), 0.6);
  const RenderView rv = renderViewFor(v, kBox, 640, 480, render::Projection::Perspective, 3);
  return {rv.camera, rv.worldFromModel};
}

struct Vec2 {
  double x, y;
};
Vec2 screen(const ClipDragView& v, const Vec3& model) {
  float x = 0, y = 0, z = 0;
  EXPECT_TRUE(render::projectToImage(v.camera, Vec3f(v.worldFromModel.transformPoint(model)), x, y, z));
  return {double(x), double(y)};
}

TEST(ClipTool, ControlsAndPlanesConvertBothWays) {
  ClipUi u;
  u.on = true;
  u.axis = 1;
  u.position = 12.5f;
  u.flip = true;
  render::ClipPlane p = clipPlaneOf(u, kBox);
  EXPECT_FLOAT_EQ(p.normal.y, -1.f);
  EXPECT_FLOAT_EQ(p.offset, -12.5f);
  ClipUi back = clipUiOf(p, kBox);
  EXPECT_EQ(back.axis, 1);
  EXPECT_TRUE(back.flip);
  EXPECT_FLOAT_EQ(back.position, 12.5f);

  // A free plane: the position is measured from the box's centre along the normal.
  ClipUi f;
  f.on = true;
  f.axis = 3;
  f.freeNormal = normalize(Vec3{1, 0, 1});
  f.position = 5;
  p = clipPlaneOf(f, kBox);
  EXPECT_NEAR(p.offset, dot(f.freeNormal, kBox.center()) + 5.0, 1e-5);
  back = clipUiOf(p, kBox);
  EXPECT_EQ(back.axis, 3);
  EXPECT_NEAR(back.position, 5.f, 1e-5);
  EXPECT_NEAR(length(back.freeNormal - f.freeNormal), 0.0, 1e-6);

  // Only the planes that are on, in order.
  ClipUis all{};
  all[1] = u;
  all[2] = f;
  const render::ClipPlanes c = clipPlanesOf(all, kBox);
  ASSERT_EQ(c.count, 2);
  EXPECT_FLOAT_EQ(c.planes[0].offset, -12.5f);
}

TEST(ClipTool, MovingTheControlsMovesThePlaneAlongItsNormal) {
  for (bool flip : {false, true}) {
    ClipUi u;
    u.on = true;
    u.axis = 0;
    u.flip = flip;
    u.position = 5;
    const float before = clipPlaneOf(u, kBox).offset;
    moveClipUi(u, 3.0, kBox);
    EXPECT_FLOAT_EQ(clipPlaneOf(u, kBox).offset, before + 3.f) << "flip " << flip;
    moveClipUi(u, 1000.0, kBox);  // held at the box's face
    EXPECT_FLOAT_EQ(u.position, flip ? -50.f : 50.f);
  }
}

// Orthographic, 1 mm a pixel: the plane x = 10 seen from the front; its normal +x points to the
// screen's left. Dragging 10 pixels right moves it 10 mm towards -x; dragging up or down moves it
// not at all (the normal has no vertical screen part).
TEST(ClipTool, DragAlongTheNormalsScreenDirectionIsExact) {
  const ClipDragView v{orthoFromAnterior(), Mat4::identity()};
  render::ClipPlane p;
  p.normal = {1.f, 0.f, 0.f};
  p.offset = 10.f;
  EXPECT_NEAR(clipDragOffsetMm(v, p, kBox, 10, 0), -10.0, 1e-3);
  EXPECT_NEAR(clipDragOffsetMm(v, p, kBox, -4, 0), 4.0, 1e-3);
  EXPECT_NEAR(clipDragOffsetMm(v, p, kBox, 0, 25), 0.0, 1e-3);
  // A 45-degree normal in the screen plane (x and z): only the motion along it counts, and the
  // plane's anchor moves with the mouse by that component.
  p.normal = Vec3f(normalize(Vec3{1, 0, 1}));
  // On the screen the normal points up and left (+x is left, +z up), one pixel per mm / sqrt(2)
  // along each: a drag up and right is perpendicular to it, a drag up and left runs along it.
  EXPECT_NEAR(clipDragOffsetMm(v, p, kBox, 6, -6), 0.0, 1e-3);
  EXPECT_NEAR(clipDragOffsetMm(v, p, kBox, -6, -6), 6.0 * std::sqrt(2.0), 1e-3);
}

// A normal along the view (the plane faces the viewer): dragging up pushes it away from the eye
// by the mm a pixel spans (1 here), whichever way the normal points.
TEST(ClipTool, APlaneFacingTheViewerMovesAwayWhenDraggedUp) {
  const ClipDragView v{orthoFromAnterior(), Mat4::identity()};
  render::ClipPlane p;
  p.normal = {0.f, 1.f, 0.f};  // towards the eye
  p.offset = 0.f;
  EXPECT_NEAR(clipDragOffsetMm(v, p, kBox, 3, -10), -10.0, 1e-3);  // away: -y, so the offset drops
  p.normal = {0.f, -1.f, 0.f};
  EXPECT_NEAR(clipDragOffsetMm(v, p, kBox, 3, -10), 10.0, 1e-3);
  EXPECT_NEAR(clipDragOffsetMm(v, p, kBox, 0, 10), -10.0, 1e-3);
}

// Perspective, a turned head and an oblique plane: after the drag the anchor's screen motion
// along the normal's screen direction equals the mouse's (the plane stays under the mouse).
TEST(ClipTool, UnderPerspectiveThePlaneFollowsTheMouse) {
  const ClipDragView v = perspectiveView();
  render::ClipPlane p;
  p.normal = Vec3f(normalize(Vec3{0.8, -0.3, 0.5}));
  p.offset = 7.f;
  const Vec3 n(p.normal);
  const Vec3 a = clipPlaneAnchor(p, kBox);
  EXPECT_NEAR(dot(n, a), 7.0, 1e-4);
  const Vec2 s0 = screen(v, a), s1 = screen(v, a + n);
  const Vec2 dir{s1.x - s0.x, s1.y - s0.y};
  const double len = std::hypot(dir.x, dir.y);
  ASSERT_GT(len, 0.5);
  const double dx = 4, dy = -3;
  const double d = clipDragOffsetMm(v, p, kBox, dx, dy);
  const Vec2 moved = screen(v, a + n * d);
  const double along = ((moved.x - s0.x) * dir.x + (moved.y - s0.y) * dir.y) / len;
  const double mouseAlong = (dx * dir.x + dy * dir.y) / len;
  EXPECT_NEAR(along, mouseAlong, 0.02 * std::fabs(mouseAlong) + 1e-3);
}

// Turning, as a trackball: 225 pixels right at 0.4 degrees a pixel is 90 degrees about the
// view's up axis (+z), which swings what faces the viewer to the right; the normal +x (screen
// left) turns to face the viewer (+y). The plane keeps its anchor.
TEST(ClipTool, TurningSwingsTheNormalAboutTheAnchor) {
  const ClipDragView v{orthoFromAnterior(), Mat4::identity()};
  render::ClipPlane p;
  p.normal = {1.f, 0.f, 0.f};
  p.offset = 10.f;
  const Vec3 a = clipPlaneAnchor(p, kBox);
  const render::ClipPlane r = rotateClipPlane(v, p, kBox, 225, 0, 0.4);
  EXPECT_NEAR(r.normal.x, 0.f, 1e-5);
  EXPECT_NEAR(r.normal.y, 1.f, 1e-5);
  EXPECT_NEAR(r.normal.z, 0.f, 1e-5);
  EXPECT_NEAR(dot(Vec3(r.normal), a), double(r.offset), 1e-4);
  // A drag down turns about the view's right axis (-x): a normal along it stays.
  const render::ClipPlane q = rotateClipPlane(v, p, kBox, 0, 100, 0.4);
  EXPECT_NEAR(q.normal.x, 1.f, 1e-5);
  // ... and one pointing up (+z) turns to face the viewer (+y), the way a trackball tips.
  render::ClipPlane z;
  z.normal = {0.f, 0.f, 1.f};
  z.offset = 20.f;
  const render::ClipPlane zr = rotateClipPlane(v, z, kBox, 0, 225, 0.4);
  EXPECT_NEAR(zr.normal.y, 1.f, 1e-5);
  EXPECT_NEAR(zr.normal.z, 0.f, 1e-5);
  // The turned plane's controls: a free plane through the same anchor.
  const ClipUi u = clipUiOf(rotateClipPlane(v, p, kBox, 30, 10, 0.4), kBox);
  EXPECT_EQ(u.axis, 3);
  EXPECT_NEAR(dot(Vec3(clipPlaneOf(u, kBox).normal), a), double(clipPlaneOf(u, kBox).offset), 1e-3);
}

// The polygon's area in its own plane (the corners are ordered around the normal).
double polygonArea(const std::vector<Vec3>& poly, const Vec3& normal) {
  Vec3 sum{0, 0, 0};
  for (std::size_t i = 0; i < poly.size(); ++i) sum = sum + cross(poly[i], poly[(i + 1) % poly.size()]);
  return 0.5 * std::fabs(dot(sum, normalize(normal)));
}

TEST(ClipTool, OutlineIsThePlanesCutThroughTheBox) {
  render::ClipPlane p;
  p.normal = {1.f, 0.f, 0.f};
  p.offset = 10.f;
  std::vector<Vec3> o = clipPlaneOutline(p, kBox);
  ASSERT_EQ(o.size(), 4u);
  for (const Vec3& c : o) EXPECT_NEAR(c.x, 10.0, 1e-9);
  EXPECT_NEAR(polygonArea(o, Vec3{1, 0, 0}), 120.0 * 120.0, 1e-6);  // the box's y-z face

  // A cube cut through its centre normal to a diagonal: a regular hexagon of side a / sqrt(2).
  const Box cube{{-50, -50, -50}, {50, 50, 50}};
  p.normal = Vec3f(normalize(Vec3{1, 1, 1}));
  p.offset = 0.f;
  o = clipPlaneOutline(p, cube);
  ASSERT_EQ(o.size(), 6u);
  const double side = 100.0 / std::sqrt(2.0);
  EXPECT_NEAR(polygonArea(o, Vec3{1, 1, 1}), 1.5 * std::sqrt(3.0) * side * side, 0.05);
  for (std::size_t i = 0; i < o.size(); ++i) EXPECT_NEAR(length(o[i] - o[(i + 1) % 6]), side, 1e-3);

  // Through a face (the plane x = 50 touches the box): the face; beyond it: nothing.
  p.normal = {1.f, 0.f, 0.f};
  p.offset = 50.f;
  EXPECT_EQ(clipPlaneOutline(p, kBox).size(), 4u);
  p.offset = 51.f;
  EXPECT_TRUE(clipPlaneOutline(p, kBox).empty());
}

TEST(ClipTool, StartingTheToolCutsAwayTheNearHalf) {
  ClipUi u;
  const Vec3 towardsEye{0, 1, 0};
  ASSERT_TRUE(startClipPlane(u, towardsEye));
  const render::ClipPlane p = clipPlaneOf(u, kBox);
  // Kept: dot(n, x) >= offset. The centre is on the plane; a point nearer the eye is cut.
  EXPECT_NEAR(dot(Vec3(p.normal), kBox.center()), double(p.offset), 1e-4);
  EXPECT_LT(dot(Vec3(p.normal), kBox.center() + towardsEye * 10.0), double(p.offset));
  EXPECT_FALSE(startClipPlane(u, towardsEye));  // on already: left as it is
}

}  // namespace
}  // namespace ll::app
