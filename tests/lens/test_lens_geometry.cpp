// Lens ROI geometry: soft border, analytic cones (perspective) and cylinders (orthographic).
#include <gtest/gtest.h>

#include <cmath>

#include "lens/lens.hpp"
#include "render/kernel/camera_setup.hpp"
#include "render/kernel/frame.hpp"
#include "render/kernel/lens_classifier.hpp"

using namespace ll;
using namespace ll::render;

namespace {

Camera testCamera(Projection proj, int w = 400, int h = 300) {
  // Eye at (10, -500, 20) looking at (10, 0, 20); up = +z.
  return lookAt({10, -500, 20}, {10, 0, 20}, {0, 0, 1}, proj, std::tan(15.0 * 3.14159265358979 / 180.0), 120.0, w, h);
}

}  // namespace

TEST(LensWeight, SoftBorderIsMonotoneAndExactOutside) {
  for (LensShape shape : {LensShape::Circle, LensShape::RoundedRect}) {
    Lens l{.cx = 100, .cy = 80, .radius = 40, .shape = shape, .aspect = 0.7f, .corner = 10, .soft = 12};
    EXPECT_EQ(lensWeight(l, l.cx, l.cy), 1.f);
    for (int dir = 0; dir < 16; ++dir) {
      float a = float(dir) * 6.2831853f / 16.f;
      float prev = 1.f;
      for (int i = 0; i <= 400; ++i) {
        float r = 0.15f * float(i);
        float w = lensWeight(l, l.cx + r * std::cos(a), l.cy + r * std::sin(a));
        ASSERT_GE(w, 0.f);
        ASSERT_LE(w, 1.f);
        ASSERT_LE(w, prev + 1e-6f) << "shape " << int(shape) << " dir " << dir << " r " << r;
        prev = w;
        float d = lensSignedDistance(l, l.cx + r * std::cos(a), l.cy + r * std::sin(a));
        if (d >= 0.f) {
          ASSERT_EQ(w, 0.f);
        } else if (d <= -12.f) {
          ASSERT_EQ(w, 1.f);
        } else {
          ASSERT_GT(w, 0.f);
          ASSERT_LT(w, 1.f);
        }
      }
    }
  }
  // Circle: half weight halfway through the border (smoothstep(0.5) = 0.5).
  Lens c{.cx = 0, .cy = 0, .radius = 50, .soft = 10};
  EXPECT_NEAR(lensWeight(c, 45.f, 0.f), 0.5f, 1e-6f);
  EXPECT_EQ(lensWeight(c, 50.f, 0.f), 0.f);
  // Rounded rectangle: half width radius, half height radius * aspect.
  Lens r{.cx = 0, .cy = 0, .radius = 50, .shape = LensShape::RoundedRect, .aspect = 0.5f, .corner = 5};
  EXPECT_EQ(lensWeight(r, 49.f, 0.f), 1.f);
  EXPECT_EQ(lensWeight(r, 0.f, 24.f), 1.f);
  EXPECT_EQ(lensWeight(r, 0.f, 26.f), 0.f);
  EXPECT_EQ(lensWeight(r, 49.5f, 24.5f), 0.f);  // cut corner
}

// Perspective: the ROI is the oblique cone with its apex at the eye through the window. Points
// are built from the cone's own parametrisation (in the camera's tangent plane, the window is a
// circle of radius R * 2 tan(fov/2) / H around the window centre's direction), not from the
// projection, and classified just inside and just outside it at many depths.
TEST(LensRoi, PerspectiveCone) {
  Camera cam = testCamera(Projection::Perspective);
  Lens l;
  l.cx = 260;  // off-centre: an oblique cone
  l.cy = 110;
  l.radius = 50;
  const float t = cam.tanHalfFovY, aspect = float(cam.width) / float(cam.height);
  const float u0 = (2.f * l.cx / float(cam.width) - 1.f) * aspect * t;
  const float v0 = (1.f - 2.f * l.cy / float(cam.height)) * t;
  const float rho = l.radius * 2.f * t / float(cam.height);
  int inside = 0, outside = 0;
  for (float z : {50.f, 300.f, 500.f, 800.f})
    for (int k = 0; k < 24; ++k) {
      float phi = float(k) * 6.2831853f / 24.f;
      for (float f : {0.f, 0.5f, 0.97f, 1.03f, 1.5f}) {
        float u = u0 + f * rho * std::cos(phi), v = v0 + f * rho * std::sin(phi);
        Vec3f p = cam.position + (cam.forward + cam.right * u + cam.up * v) * z;
        float w = lensWeightAtPoint(l, cam, p);
        if (f < 1.f) {
          EXPECT_EQ(w, 1.f) << "z " << z << " phi " << phi << " f " << f;
          ++inside;
        } else {
          EXPECT_EQ(w, 0.f) << "z " << z << " phi " << phi << " f " << f;
          ++outside;
        }
      }
    }
  EXPECT_EQ(inside, 4 * 24 * 3);
  EXPECT_EQ(outside, 4 * 24 * 2);
  // Depth range: the cone cut to view depths [400, 600].
  l.depthNear = 400;
  l.depthFar = 600;
  Vec3f axis = cam.forward + cam.right * u0 + cam.up * v0;
  EXPECT_EQ(lensWeightAtPoint(l, cam, cam.position + axis * 300.f), 0.f);
  EXPECT_EQ(lensWeightAtPoint(l, cam, cam.position + axis * 500.f), 1.f);
  EXPECT_EQ(lensWeightAtPoint(l, cam, cam.position + axis * 700.f), 0.f);
}

// Orthographic: the ROI is a cylinder along the view direction, radius R * 2 h / H mm.
TEST(LensRoi, OrthographicCylinder) {
  Camera cam = testCamera(Projection::Orthographic);
  Lens l{.cx = 150, .cy = 200, .radius = 30};
  const float mmPerPx = 2.f * cam.orthoHalfHeight / float(cam.height);
  const float aspect = float(cam.width) / float(cam.height);
  Vec3f axis0 = cam.position + cam.right * ((2.f * l.cx / float(cam.width) - 1.f) * aspect * cam.orthoHalfHeight) +
                cam.up * ((1.f - 2.f * l.cy / float(cam.height)) * cam.orthoHalfHeight);
  const float R = l.radius * mmPerPx;
  for (float z : {1.f, 200.f, 2000.f})
    for (int k = 0; k < 24; ++k) {
      float phi = float(k) * 6.2831853f / 24.f;
      Vec3f off = cam.right * std::cos(phi) + cam.up * std::sin(phi);
      EXPECT_EQ(lensWeightAtPoint(l, cam, axis0 + cam.forward * z + off * (0.97f * R)), 1.f);
      EXPECT_EQ(lensWeightAtPoint(l, cam, axis0 + cam.forward * z + off * (1.03f * R)), 0.f);
    }
}

// The per-ray classifier agrees with the point test at every sample of every ray, both
// projections, with a soft border and a depth range.
TEST(LensRoi, PerRayWeightMatchesPointTest) {
  for (Projection proj : {Projection::Perspective, Projection::Orthographic}) {
    Camera cam = testCamera(proj, 80, 60);
    FrameParams f;
    f.camera = cam;
    f.renderWidth = cam.width;
    f.renderHeight = cam.height;
    LensClassifier c;
    c.viewForward = cam.forward;
    Lens l{.cx = 45, .cy = 25, .radius = 18, .soft = 6, .depthNear = 480, .depthFar = 530};
    c.lenses.add(l);
    int in = 0;
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x) {
        RayContext ray = makeRay(f, x, y);
        auto pr = c.forRay(ray);
        for (float t : {100.f, 470.f, 490.f, 505.f, 528.f, 560.f}) {
          Vec3f p = ray.originWorld + ray.dirWorld * t;
          float wp = lensWeightAtPoint(l, cam, p);
          ASSERT_NEAR(pr.weightAt(t), wp, 2e-3f) << x << "," << y << " t " << t;
          in += wp > 0.f;
        }
      }
    EXPECT_GT(in, 100);
  }
}

TEST(LensRoi, ProjectInvertsMakeRay) {
  Camera cam = testCamera(Projection::Perspective, 64, 48);
  FrameParams f;
  f.camera = cam;
  f.renderWidth = 64;
  f.renderHeight = 48;
  for (int y = 0; y < 48; y += 5)
    for (int x = 0; x < 64; x += 7) {
      RayContext r = makeRay(f, x, y);
      float px, py, z;
      ASSERT_TRUE(projectToImage(cam, r.originWorld + r.dirWorld * 321.f, px, py, z));
      EXPECT_NEAR(px, float(x) + 0.5f, 1e-3f);
      EXPECT_NEAR(py, float(y) + 0.5f, 1e-3f);
    }
}
