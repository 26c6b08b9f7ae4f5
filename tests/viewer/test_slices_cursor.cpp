// Slice panes, the cursor, picking, "look here" and sessions, without a window.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <fstream>

#include "app/controller/view_mapping.hpp"
#include "app/viewer/core/cpu_frame_renderer.hpp"
#include "app/viewer/core/session.hpp"
#include "app/viewer/core/slice_view.hpp"
#include "core/error.hpp"
#include "render/kernel/lens_classifier.hpp"
#include "support/test_data.hpp"

namespace ll::app {
namespace {

// n^3 uint8 volume, 2 mm voxels, origin at -(n-1) mm so the box is centred on 0; value `inner`
// in the voxels with i, j, k in [lo, hi], else 0. Optionally the x >= 0 half gets `right`.
std::shared_ptr<Volume> cubePhantom(int n, int lo, int hi, std::uint8_t inner, std::uint8_t right = 0) {
  Mat4 m = Mat4::identity();
  for (int a = 0; a < 3; ++a) {
    m.m[a][a] = 2.0;
    m.m[a][3] = -(n - 1);
  }
  auto v = std::make_shared<Volume>(Dims{n, n, n}, VoxelType::UInt8, m);
  auto* d = v->dataAs<std::uint8_t>();
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        std::uint8_t val = (i >= lo && i <= hi && j >= lo && j <= hi && k >= lo && k <= hi) ? inner : 0;
        if (right && 2.0 * i - (n - 1) >= 0) val = right;
        d[v->index(i, j, k)] = val;
      }
  return v;
}

TransferFunction oneBand(float b0, float b1, float b2, float b3) {
  TransferFunction tf;
  tf.mode = TfMode::Disjoint;
  Band b;
  b.name = "tissue";
  b.shape = Trapezoid{b0, b1, b2, b3, 1.f, 0.f, 0.f, 1.f};
  tf.bands.push_back(b);
  return tf;
}

TEST(SliceView, ClickGivesTheAnalyticWorldPoint) {
  const Box bounds{{-100, -120, -80}, {100, 120, 80}};  // 200 x 240 x 160 mm
  const Vec3 cursor{10, 20, 30};
  const PaneRect pane{300, 50, 400, 300};
  // Axial, radiological: 240 mm of A-P over 300 px and 200 mm of R-L over 400 px -> 0.8 mm/px.
  SliceFrame f = sliceFrame(SliceAxis::Axial, Convention::Radiological, bounds, cursor, pane);
  EXPECT_DOUBLE_EQ(f.mmPerPixel, 0.8);
  // Pane centre (500, 200) -> the box centre in the plane, at the cursor's z.
  Vec3 w = f.worldAt(500, 200);
  EXPECT_NEAR(w.x, 0, 1e-9);
  EXPECT_NEAR(w.y, 0, 1e-9);
  EXPECT_NEAR(w.z, 30, 1e-9);
  // 50 px left and 25 px up: radiological puts the patient's right (+x) on the left, anterior up.
  w = f.worldAt(450, 175);
  EXPECT_NEAR(w.x, 40, 1e-9);
  EXPECT_NEAR(w.y, 20, 1e-9);
  EXPECT_NEAR(w.z, 30, 1e-9);
  double px, py;
  f.paneAt(w, px, py);
  EXPECT_NEAR(px, 450, 1e-9);
  EXPECT_NEAR(py, 175, 1e-9);
  // Neurological: the same pixel is on the patient's left.
  SliceFrame g = sliceFrame(SliceAxis::Axial, Convention::Neurological, bounds, cursor, pane);
  EXPECT_NEAR(g.worldAt(450, 175).x, -40, 1e-9);
  // Coronal: up is superior, the plane through the cursor's y; sagittal: anterior on the left.
  SliceFrame c = sliceFrame(SliceAxis::Coronal, Convention::Radiological, bounds, cursor, pane);
  w = c.worldAt(500, 150);  // 50 px above the centre
  EXPECT_NEAR(w.y, 20, 1e-9);
  EXPECT_NEAR(w.z, 50 * c.mmPerPixel, 1e-9);
  SliceFrame s = sliceFrame(SliceAxis::Sagittal, Convention::Radiological, bounds, cursor, pane);
  w = s.worldAt(400, 200);  // 100 px left of the centre
  EXPECT_NEAR(w.x, 10, 1e-9);
  EXPECT_NEAR(w.y, 100 * s.mmPerPixel, 1e-9);
}

TEST(SliceView, OrientationLetters) {
  auto letters = [](SliceAxis a, Convention c) {
    EdgeLetters e = edgeLetters(slicePlane(a, c));
    return std::string{e.left, e.right, e.top, e.bottom};
  };
  EXPECT_EQ(letters(SliceAxis::Axial, Convention::Radiological), "RLAP");
  EXPECT_EQ(letters(SliceAxis::Axial, Convention::Neurological), "LRAP");
  EXPECT_EQ(letters(SliceAxis::Coronal, Convention::Radiological), "RLSI");
  EXPECT_EQ(letters(SliceAxis::Coronal, Convention::Neurological), "LRSI");
  EXPECT_EQ(letters(SliceAxis::Sagittal, Convention::Radiological), "APSI");
}

TEST(SliceView, LayoutsSplitTheView) {
  const PaneRect v{380, 0, 901, 801};
  PaneLayout q = layoutPanes(Layout::Quad, v);
  for (int i = 0; i < 4; ++i) EXPECT_FLOAT_EQ(q.pane[i].w, 450.f);
  EXPECT_EQ(paneAt(q, 400, 10), int(SliceAxis::Axial));
  EXPECT_EQ(paneAt(q, 1000, 10), int(SliceAxis::Sagittal));
  EXPECT_EQ(paneAt(q, 400, 700), int(SliceAxis::Coronal));
  EXPECT_EQ(paneAt(q, 1000, 700), kPane3d);
  PaneLayout t = layoutPanes(Layout::ThreeD, v);
  EXPECT_EQ(paneAt(t, 400, 10), kPane3d);
  EXPECT_EQ(t.pane[0].w, 0.f);
  PaneLayout s = layoutPanes(Layout::Slices, v);
  EXPECT_EQ(s.pane[kPane3d].w, 0.f);
  EXPECT_EQ(paneAt(s, 1200, 400), int(SliceAxis::Sagittal));
}

// Grey values between two voxel planes: the linear mix of the planes around the cursor's depth,
// texel by texel, for each pane and both conventions: on an axis-aligned grid, on one turned by
// 90 degrees about z (texels are voxels along other axes: the voxel-plane path), and on one with
// 4 mm slices (half-voxel steps along z: the general trilinear path).
TEST(SliceView, GreyValuesInterpolateBetweenVoxelPlanes) {
  constexpr int n = 8;
  auto value = [](int i, int j, int k) { return float(i + 10 * j + 100 * k); };
  enum Grid { Plain, Turned, ThickSlices };
  auto make = [&](Grid g) {
    Mat4 m = Mat4::identity();
    for (int a = 0; a < 3; ++a) m.m[a][a] = 2.0;
    if (g == ThickSlices) m.m[2][2] = 4.0;
    if (g == Turned) {  // voxel i runs along +y, voxel j along -x
      m.m[0][0] = 0;
      m.m[1][1] = 0;
      m.m[1][0] = 2.0;
      m.m[0][1] = -2.0;
    }
    auto v = std::make_shared<Volume>(Dims{n, n, n}, VoxelType::Float32, m);
    float* d = v->dataAs<float>();
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) d[v->index(i, j, k)] = value(i, j, k);
    return v;
  };
  SliceLook look;
  look.wl = {1000, 500};  // 0 black, 1000 white
  look.overlayOpacity = 0;
  for (Grid g : {Plain, Turned, ThickSlices}) {
    auto v = make(g);
    const Box b = v->worldBounds();
    const Mat4 vfw = v->voxelFromWorld();
    for (int a = 0; a < kSliceAxes; ++a)
      for (Convention c : {Convention::Radiological, Convention::Neurological}) {
        // The cursor a quarter of the way between two voxel planes.
        const Vec3 cursor = b.center() + slicePlane(SliceAxis(a), c).normal * 0.5;
        const SliceImage im = renderSlice(*v, slicePlane(SliceAxis(a), c), b, cursor, look);
        for (int tj = 0; tj < im.rgba.height(); ++tj)
          for (int ti = 0; ti < im.rgba.width(); ++ti) {
            const Vec3 w = im.originWorld + im.plane.right * ((ti + 0.5) * im.texelMm) -
                           im.plane.up * ((tj + 0.5) * im.texelMm);
            Vec3 p = vfw.transformPoint(w);
            if (p.x < -0.5 || p.y < -0.5 || p.z < -0.5 || p.x > n - 0.5 || p.y > n - 0.5 || p.z > n - 0.5) continue;
            for (int q = 0; q < 3; ++q) p[q] = std::clamp(p[q], 0.0, double(n - 1));
            const int i0 = int(std::floor(p.x)), j0 = int(std::floor(p.y)), k0 = int(std::floor(p.z));
            const double fx = p.x - i0, fy = p.y - j0, fz = p.z - k0;
            auto at = [&](int i, int j, int k) {
              return double(value(std::min(i, n - 1), std::min(j, n - 1), std::min(k, n - 1)));
            };
            double expected = 0;
            for (int dk = 0; dk < 2; ++dk)
              for (int dj = 0; dj < 2; ++dj)
                for (int di = 0; di < 2; ++di)
                  expected += (di ? fx : 1 - fx) * (dj ? fy : 1 - fy) * (dk ? fz : 1 - fz) * at(i0 + di, j0 + dj, k0 + dk);
            EXPECT_NEAR(im.rgba.at(ti, tj).r, expected / 1000.0 * 255.0, 0.51)
                << "grid " << int(g) << " " << sliceAxisName(SliceAxis(a)) << " texel " << ti << "," << tj;
          }
      }
  }
}

// The overlay sits on the voxels of its band, and the patient's right is on the image's left
// in the radiological convention.
TEST(SliceView, OverlayOnTheRightVoxelsAndSides) {
  auto v = cubePhantom(16, 0, -1, 0, 200);  // x >= 0 (patient's right): 200, left: 0
  TransferFunction tf = oneBand(150, 160, 220, 230);
  SliceLook look;
  look.wl = {200, 100};  // 0 black, 200 white
  look.tf = &tf;
  look.overlayOpacity = 0.5f;
  const Box b = v->worldBounds();
  SliceImage im = renderSlice(*v, slicePlane(SliceAxis::Axial, Convention::Radiological), b, {0, 0, 0}, look);
  ASSERT_EQ(im.rgba.width(), 16);  // 32 mm at 2 mm texels
  ASSERT_EQ(im.rgba.height(), 16);
  // Left of the image = +x = 200 = white blended with the band's red at 0.5.
  Rgba8 left = im.rgba.at(2, 8), right = im.rgba.at(13, 8);
  EXPECT_EQ(left.r, 255);
  EXPECT_NEAR(left.g, 128, 1);
  EXPECT_NEAR(left.b, 128, 1);
  EXPECT_EQ(right.r, 0);
  EXPECT_EQ(right.g, 0);
  // Neurological: mirrored.
  SliceImage n = renderSlice(*v, slicePlane(SliceAxis::Axial, Convention::Neurological), b, {0, 0, 0}, look);
  EXPECT_EQ(n.rgba.at(2, 8).r, 0);
  EXPECT_EQ(n.rgba.at(13, 8).r, 255);
  // Texel centres map back to the world: texel (2, 8) of the radiological slice is at x > 0.
  const Vec3 c = im.originWorld + im.plane.right * (2.5 * im.texelMm) - im.plane.up * (8.5 * im.texelMm);
  EXPECT_GT(c.x, 0);
  EXPECT_EQ(sliceStepMm(*v, im.plane), 2.0);
}

TEST(SliceView, AutoWindowSkipsTheBackground) {
  Histogram h;
  h.lo = 0;
  h.hi = 100;
  h.counts.assign(100, 0);
  h.counts[0] = 1000000;  // air
  for (int b = 40; b < 60; ++b) h.counts[std::size_t(b)] = 100;
  WindowLevel wl = autoWindowLevel(h);
  EXPECT_NEAR(wl.level, 50, 1.5);
  EXPECT_NEAR(wl.window, 20, 2.5);
}

// A 2 mm cube phantom seen from the front: the click at the image centre finds the cube's
// anterior face, where the interpolated value first enters the band.
TEST(Cursor, PickFindsTheFirstVisibleSample) {
  auto v = cubePhantom(32, 10, 21, 100);  // voxels 10..21: world [-11, 11] mm
  ViewState view;
  view.lenses.clear();
  RenderSnapshot snap = snapshotFor(view, oneBand(50, 60, 255, 255), {1}, render::RenderSettings{}, ProgressiveOptions{},
                                    render::Projection::Perspective, v->worldBounds(), 200, 200);
  snap.tfGeneration = 1;
  CpuFrameRenderer r(v, 1, render::SimdLevel::Auto, false);
  std::optional<Vec3> hit = r.pick(snap, 100, 100);
  ASSERT_TRUE(hit);
  // Anterior view: the eye is at +y. Voxel 21 (y = 11 mm) holds 100, voxel 22 (13 mm) holds 0:
  // the value is 50 half way, at y = 12 mm; samples are 0.5 voxel = 1 mm apart.
  EXPECT_NEAR(hit->y, 12.0, 1.0 + 1e-3);
  EXPECT_LE(hit->y, 12.0 + 1e-3);
  EXPECT_NEAR(hit->x, 0.0, 0.5);
  EXPECT_NEAR(hit->z, 0.0, 0.5);
  // A corner ray misses the cube: nothing visible.
  EXPECT_FALSE(r.pick(snap, 2, 2));
  // Off the image: nothing.
  EXPECT_FALSE(r.pick(snap, -1, 5));
}

TEST(Cursor, LookHerePutsTheLensOnThePoint) {
  auto v = cubePhantom(32, 10, 21, 100);
  ViewState view;
  view.camera.azimuthDeg = 30;
  view.model.rotation = Quat::fromAxisAngle({0, 0, 1}, 0.3);
  const Vec3 cursor{5, -4, 7};
  const Box b = v->worldBounds();
  ASSERT_TRUE(lookHere(view, b, 320, 240, render::Projection::Perspective, cursor, 20.0));
  RenderView rv = renderViewFor(view, b, 320, 240, render::Projection::Perspective, 1);
  ASSERT_EQ(rv.lenses.count, 1);
  const Lens& l = rv.lenses.lenses[0];
  const Vec3f shown = Vec3f(rv.worldFromModel.transformPoint(cursor));
  float px, py, depth;
  ASSERT_TRUE(render::projectToImage(rv.camera, shown, px, py, depth));
  EXPECT_NEAR(l.cx, px, 1e-3);
  EXPECT_NEAR(l.cy, py, 1e-3);
  EXPECT_TRUE(l.hasDepth());
  EXPECT_LT(l.depthNear, depth);
  EXPECT_NEAR(l.depthFar, depth + 20.f, 1e-3);
  // The point is inside the lens's region: the rendered lens region contains it.
  EXPECT_GT(render::lensWeightAtPoint(l, rv.camera, shown), 0.99f);
  // A point 30 mm further away along the view is beyond the depth range.
  const Vec3f behind = shown + rv.camera.forward * 30.f;
  EXPECT_EQ(render::lensWeightAtPoint(l, rv.camera, behind), 0.f);
}

Session sampleSession() {
  Session s;
  s.input = "/data/head.nii.gz";
  s.frame = 0;
  s.tf = oneBand(50, 60, 255, 255);
  s.bandVisible = {1};
  s.view.model.rotation = Quat::fromAxisAngle({0.3, 1, 0.2}, 0.7);
  s.view.model.translation = {1.5, -2.25, 3};
  s.view.camera.azimuthDeg = 33.3;
  s.view.camera.elevationDeg = -12.5;
  s.view.camera.zoom = 1.7;
  s.view.lenses[0].x = 0.31;
  s.view.lenses[0].radius = 0.17;
  s.view.lenses[0].mode = LensMode::CutAway;
  s.view.lenses[0].depthFar = 123.5;
  s.projection = render::Projection::Orthographic;
  s.settings.stepVoxels = 0.75f;
  s.settings.background = Rgbaf{0.1f, 0.2f, 0.3f, 1.f};
  s.width = 300;
  s.height = 200;
  s.slices.layout = Layout::Quad;
  s.slices.convention = Convention::Neurological;
  s.slices.wl = {80, 40};
  s.slices.cursor = {1.25, -7.5, 12};
  s.slices.lookHere = true;
  return s;
}

TEST(Session, RoundTripsEveryField) {
  const Session s = sampleSession();
  const Session r = parseSession(sessionToJson(s), "/tmp/x/session.json");
  EXPECT_EQ(r.input, s.input);
  EXPECT_EQ(r.tf.bands.size(), 1u);
  EXPECT_EQ(r.tf.bands[0].shape.b1, 60.f);
  EXPECT_EQ(r.view.model.rotation.x, s.view.model.rotation.x);  // exact: doubles round-trip
  EXPECT_EQ(r.view.model.translation.y, -2.25);
  EXPECT_EQ(r.view.camera.azimuthDeg, 33.3);
  EXPECT_EQ(r.view.camera.zoom, 1.7);
  ASSERT_EQ(r.view.lenses.size(), 1u);
  EXPECT_EQ(r.view.lenses[0].x, 0.31);
  EXPECT_EQ(r.view.lenses[0].mode, LensMode::CutAway);
  EXPECT_EQ(r.view.lenses[0].depthFar, 123.5);
  EXPECT_EQ(r.projection, render::Projection::Orthographic);
  EXPECT_EQ(r.settings.stepVoxels, 0.75f);
  EXPECT_EQ(r.settings.background.b, 0.3f);
  EXPECT_EQ(r.width, 300);
  EXPECT_EQ(r.slices.layout, Layout::Quad);
  EXPECT_EQ(r.slices.convention, Convention::Neurological);
  EXPECT_EQ(r.slices.wl.window, 80);
  EXPECT_EQ(r.slices.cursor.y, -7.5);
  EXPECT_TRUE(r.slices.lookHere);
  // A relative input is relative to the session file's folder.
  Session rel = s;
  rel.input = "head.nii.gz";
  EXPECT_EQ(parseSession(sessionToJson(rel), "/tmp/x/session.json").input, std::filesystem::path("/tmp/x/head.nii.gz"));
}

void expectInputError(const std::string& text, const std::string& field) {
  try {
    parseSession(text, "s.json");
    FAIL() << "expected an InputError for " << field;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "s.json");
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

TEST(Session, BadFilesAreInputErrorsNamingTheField) {
  const std::string good = sessionToJson(sampleSession());
  auto edit = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    auto p = t.find(from);
    EXPECT_NE(p, std::string::npos) << from;
    return t.replace(p, from.size(), to);
  };
  expectInputError("{not json", "");
  expectInputError(edit("\"version\": 1", "\"version\": 7"), "version");
  expectInputError(edit("\"format\": \"layerlens-session\"", "\"format\": \"x\""), "format");
  expectInputError(edit("\"layout\": \"quad\"", "\"layout\": \"five\""), "slices.layout");
  expectInputError(edit("\"zoom\": 1.7", "\"zoom\": \"big\""), "camera.zoom");
  expectInputError(edit("\"width\": 300", "\"width\": 0"), "render.width");
  expectInputError(edit("\"activeLens\": 0", "\"activeLens\": 0, \"extra\": 1"), "extra");
  expectInputError(edit("\"layer\": 0,\n      \"mode\"", "\"layer\": 5,\n      \"mode\""), "lenses[0].layer");
  EXPECT_THROW(loadSession(ll::test::scratchDir() / "no_such_session.json"), InputError);
}

}  // namespace
}  // namespace ll::app

namespace ll::app {
namespace {

// A clip plane keeps x >= 2 mm of a cube (the volume's frame): seen from the front (the image's
// right is the patient's left, -x), the image's left half shows the cube, its right half is
// empty, on the plain path (scalar and, for 16-bit data, the packets fall back) and in a pick.
TEST(ClipPlanes, CutTheRenderAndThePick) {
  for (VoxelType type : {VoxelType::UInt8, VoxelType::Int16}) {
    auto src = cubePhantom(32, 6, 25, 100);
    auto v = std::make_shared<Volume>(src->dims(), type, src->worldFromVoxel());
    for (std::int64_t i = 0; i < v->voxelCount(); ++i) {
      if (type == VoxelType::UInt8) v->dataAs<std::uint8_t>()[i] = src->dataAs<std::uint8_t>()[i];
      else v->dataAs<std::int16_t>()[i] = std::int16_t(src->dataAs<std::uint8_t>()[i]);
    }
    ViewState view;
    view.lenses.clear();
    render::RenderSettings settings;
    settings.shading = false;
    RenderSnapshot snap = snapshotFor(view, oneBand(50, 60, 255, 255), {1}, settings, ProgressiveOptions{},
                                      render::Projection::Orthographic, v->worldBounds(), 200, 200);
    snap.tfGeneration = 1;
    CpuFrameRenderer r(v, 1, render::SimdLevel::Auto, false);
    std::atomic<bool> cancel{false};
    Image full, cut;
    FrameStats st;
    ASSERT_TRUE(r.render(snap, 1, 1.f, cancel, full, st));
    snap.settings.clip.planes[0] = render::ClipPlane{Vec3f{1.f, 0.f, 0.f}, 2.f};
    snap.settings.clip.count = 1;
    ASSERT_TRUE(r.render(snap, 1, 1.f, cancel, cut, st));
    // 0.54 mm a pixel (the orthographic height frames the box's diagonal): the cube, x in
    // [-19, 19] mm, spans about 65 .. 135 px; pixel 120 is at x = -10.7 mm, pixel 80 at +10.7.
    const int y = 100;
    EXPECT_GT(full.at(120, y).r, 100);
    EXPECT_EQ(cut.at(120, y).r, 0) << "cut side still drawn";
    EXPECT_GT(cut.at(80, y).r, 100);
    EXPECT_EQ(cut.at(80, y).r, full.at(80, y).r) << "kept side changed";
    // The pick on the cut side sees nothing; on the kept side it finds the front face.
    EXPECT_FALSE(r.pick(snap, 120, y));
    std::optional<Vec3> hit = r.pick(snap, 80, y);
    ASSERT_TRUE(hit);
    EXPECT_GT(hit->x, 2.0);
    // Session round trip keeps the plane.
    Session s = sampleSession();
    s.settings.clip = snap.settings.clip;
    Session back = parseSession(sessionToJson(s), "s.json");
    ASSERT_EQ(back.settings.clip.count, 1);
    EXPECT_EQ(back.settings.clip.planes[0].offset, 2.f);
    EXPECT_EQ(back.settings.clip.planes[0].normal.x, 1.f);
  }
}

}  // namespace
}  // namespace ll::app
