// The viewer in a real window: `layerlens view CT --replay REC --screenshot out.png
// --exit-after-frames N` under the current display or xvfb-run, then the PNG is checked by pixel
// statistics (the head fills the view; the lens outline is there and the image inside the lens
// differs from the context around it). Skips, saying why, when no display can be had.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>

#include "app/viewer/core/cpu_frame_renderer.hpp"
#include "app/viewer/core/render_worker.hpp"
#include "app/viewer/core/scene.hpp"
#include "app/viewer/core/session.hpp"
#include "app/viewer/core/slice_view.hpp"
#include "faults/shell_phantom.hpp"
#include "io/png.hpp"
#include "io/volume_io.hpp"
#include "support/run_cli.hpp"
#include "support/test_data.hpp"

namespace ll::test {
namespace {

namespace fs = std::filesystem;

bool haveXvfbRun() { return std::system("command -v xvfb-run >/dev/null 2>&1") == 0; }

// "" when a display is there, the xvfb-run prefix when one can be made, nullopt otherwise.
std::optional<std::string> displayPrefix() {
  if (const char* d = std::getenv("DISPLAY"); d && *d) return std::string();
  if (haveXvfbRun()) return std::string("xvfb-run -a -s \"-screen 0 1280x1024x24\" ");
  return std::nullopt;
}

[[maybe_unused]] CliResult runView(const std::string& args) {
  auto prefix = displayPrefix();
  std::string cmd = *prefix + layerlensExe().string() + " view " + args + " 2>&1";
  CliResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) r.out += buf;
  int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  return r;
}

TEST(ViewCommand, MissingViewerIsExit2WithAMessage) {
  ::setenv("LAYERLENS_VIEWER_EXE", "/nonexistent/layerlens-viewer", 1);
  CliResult r = runCli("view whatever.nii.gz");
  ::unsetenv("LAYERLENS_VIEWER_EXE");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("viewer"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("not built"), std::string::npos) << r.out;
}

// A session saved from the viewer core renders through `layerlens render --session` into the
// image the viewer's render thread makes for it (its sharp pass), pixel for pixel.
TEST(RenderSession, ReproducesTheViewersImage) {
  const fs::path dir = scratchDir() / "session";
  fs::create_directories(dir);
  // A phantom: a ball of value 200 in a 40^3 uint8 volume, 1.5 mm voxels.
  Volume v(Dims{40, 40, 40}, VoxelType::UInt8, Mat4::identity());
  Mat4 m = Mat4::identity();
  for (int a = 0; a < 3; ++a) m.m[a][a] = 1.5;
  v.setWorldFromVoxel(m);
  for (int k = 0; k < 40; ++k)
    for (int j = 0; j < 40; ++j)
      for (int i = 0; i < 40; ++i)
        v.dataAs<std::uint8_t>()[v.index(i, j, k)] =
            std::uint8_t(std::hypot(i - 19.5, j - 21.0, k - 18.0) < 14.0 ? 200 - 3 * std::abs(i - 20) : 0);
  const fs::path vol = dir / "ball.nii.gz";
  io::writeVolume(v, vol);
  app::Scene scene = app::loadScene(vol, "");
  app::Session s;
  s.input = vol;
  s.tf = scene.tf;
  s.bandVisible.assign(s.tf.bands.size(), 1);
  s.view.layerCount = int(s.tf.bands.size());
  s.view.camera.azimuthDeg = 35;
  s.view.camera.elevationDeg = 20;
  s.view.model.rotation = app::Quat::fromAxisAngle({0, 1, 0.5}, 0.4);
  s.view.lenses[0].x = 0.4;
  s.view.lenses[0].layer = int(s.tf.bands.size()) - 1;
  s.width = 160;
  s.height = 120;
  const fs::path file = dir / "view.json";
  app::saveSession(s, file);
  const fs::path out = dir / "session.png";
  CliResult r = runCli("render --session " + file.string() + " -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  Image cli = io::readPng(out);
  // The viewer's path: the snapshot it submits, through its render thread's adapter.
  app::RenderSnapshot snap = app::snapshotFor(app::loadSession(file), scene.volume->worldBounds());
  snap.tfGeneration = 7;
  app::CpuFrameRenderer renderer(scene.volume, 1, render::SimdLevel::Auto, scene.labelSampling);
  std::atomic<bool> cancel{false};
  Image viewer;
  app::FrameStats st;
  ASSERT_TRUE(renderer.render(snap, app::RenderWorker::sharpestDivisor(snap.progressive), 1.f, cancel, viewer, st));
  ASSERT_EQ(cli.width(), 160);
  ASSERT_EQ(cli.height(), 120);
  std::size_t lit = 0, differ = 0;
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x) {
      const Rgba8 a = cli.at(x, y), b = viewer.at(x, y);
      if (a.r || a.g || a.b) ++lit;
      if (a.r != b.r || a.g != b.g || a.b != b.b || a.a != b.a) ++differ;
    }
  EXPECT_GT(lit, 1000u) << "the ball is not in the image";
  EXPECT_EQ(differ, 0u);
  // A bad session is one line and exit 2.
  std::ofstream(dir / "bad.json") << "{\"format\": \"layerlens-session\", \"version\": 99}";
  r = runCli("render --session " + (dir / "bad.json").string() + " -o " + (dir / "bad.png").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("version"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "bad.png"));
  // The session holds its clip planes: --clip beside it is refused, not ignored.
  r = runCli("render --session " + file.string() + " --clip 1,0,0 -o " + (dir / "bad.png").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--clip"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "bad.png"));
}

#ifdef LAYERLENS_HAVE_VIEWER

TEST(ViewCommand, BadInputIsExit2BeforeAnyWindow) {
  CliResult r = runCli("view /no/such/volume.nii.gz --exit-after-frames 1");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("/no/such/volume.nii.gz"), std::string::npos) << r.out;
  r = runCli("view x.nii.gz --size 12");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--size"), std::string::npos) << r.out;
}

// A head phantom in HU (air, skin, bone, brain), n^3 int16, written to `file` (uncompressed: quick).
fs::path headPhantom(const fs::path& file, int n) {
  io::writeVolume(shellVolume(n, {0.95, 0.85, 0.75}, {-1000, 40, 1200, 35}), file);
  return file;
}

std::string gibArg(double bytes) { return std::to_string(bytes / double(1ull << 30)); }

// The renderers' own data over --mem-cap-gib (the volume fits, their tables do not): one line and
// exit 2 before the window opens, as `layerlens render` (no display needed).
TEST(ViewCommand, OverTheMemoryCapIsExit2BeforeAnyWindow) {
  const fs::path head = headPhantom(scratchDir() / "head48.nii", 48);  // 221 KiB
  CliResult r = runCli("view " + head.string() + " --mem-cap-gib " + gibArg(4 << 20) + " --exit-after-frames 1");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("layerlens view: error: " + head.string() + ": memory: rendering needs "), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("tables 16.0 MiB), over the memory cap of 4.0 MiB (--mem-cap-gib)"), std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("window"), std::string::npos) << "refused before any window: " << r.out;
}

TEST(ViewCommand, HelpIsTheViewersHelp) {
  CliResult r = runCli("view --help");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("--exit-after-frames"), std::string::npos) << r.out;
}

// Pixels in the annulus [r0, r1) around (cx, cy): how many are lit (not the dark background),
// and how many of those are reddish (skin and muscle in the ct-head TF; bone is grey-white).
struct Stats {
  double pixels = 0, lit = 0, red = 0;
  double litShare() const { return pixels > 0 ? lit / pixels : 0; }
  double redShare() const { return lit > 0 ? red / lit : 0; }
};

Stats annulus(const Image& im, double cx, double cy, double r0, double r1) {
  Stats s;
  for (int y = 0; y < im.height(); ++y)
    for (int x = 0; x < im.width(); ++x) {
      double d = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
      if (d < r0 || d >= r1) continue;
      const Rgba8& p = im.at(x, y);
      ++s.pixels;
      if (0.299 * p.r + 0.587 * p.g + 0.114 * p.b <= 40) continue;
      ++s.lit;
      if (p.r - p.g > 30) ++s.red;
    }
  return s;
}

// Pixels of the viewer's error message box (dark red) in the top 120 rows of a screenshot.
int messageBoxPixels(const Image& im) {
  int red = 0;
  for (int y = 0; y < std::min(120, im.height()); ++y)
    for (int x = 0; x < im.width(); ++x) {
      const Rgba8 p = im.at(x, y);
      red += (p.r > 110 && p.r < 170 && p.g < 40 && p.b < 40) ? 1 : 0;
    }
  return red;
}

bool isOutline(const Rgba8& p) { return p.r > 200 && p.g > 180 && p.b < 140 && p.r - p.b > 100; }

TEST(ViewerWindow, ReplayScreenshotShowsHeadAndLens) {
  const fs::path ct = dataPath("ct/invesalius_cranium0051_head_ct_hu.nii.gz");
  const fs::path rec = dataPath("leap/gun.json");
  LL_REQUIRE_DATA(ct);
  LL_REQUIRE_DATA(rec);
  if (!displayPrefix()) GTEST_SKIP() << "no display: DISPLAY is unset and xvfb-run is not installed";
  const fs::path out = scratchDir() / "view.png";
  // gun.json: a right hand pointing, which steers the lens. Played 1000x fast, the whole
  // recording is in before the frames run out, so the final view (and the screenshot, taken when
  // the sharp pass is in) does not depend on the machine's speed. Panels hidden: the whole
  // 640x480 window is the render view; the lens outline stays. The lens shows bone (ct-head's
  // innermost band); around it the context TF shows skin and muscle.
  CliResult r = runView(ct.string() + " --replay " + rec.string() + " --replay-speed 1000 --screenshot " +
                        out.string() + " --exit-after-frames 20 --size 640x480 --hide-ui");
  if (r.code == 3) GTEST_SKIP() << "no window could be opened (no OpenGL 3.3 display): " << r.out;
  ASSERT_EQ(r.code, 0) << r.out;
  ASSERT_TRUE(fs::exists(out)) << r.out;
  Image im = io::readPng(out);
  ASSERT_EQ(im.width(), 640);
  ASSERT_EQ(im.height(), 480);

  // The lens outline (drawn in yellow over the image): find it, fit centre and radius.
  double sx = 0, sy = 0, n = 0;
  for (int y = 0; y < im.height(); ++y)
    for (int x = 0; x < im.width(); ++x)
      if (isOutline(im.at(x, y))) {
        sx += x + 0.5;
        sy += y + 0.5;
        ++n;
      }
  ASSERT_GT(n, 200) << "no lens outline in the screenshot";
  const double cx = sx / n, cy = sy / n;
  double rr = 0;
  for (int y = 0; y < im.height(); ++y)
    for (int x = 0; x < im.width(); ++x)
      if (isOutline(im.at(x, y))) rr += std::hypot(x + 0.5 - cx, y + 0.5 - cy);
  const double radius = rr / n;
  // The replay moved the lens off the default centre (0.5, 0.5) of the 640x480 view.
  EXPECT_GT(std::hypot(cx - 320, cy - 240), 10.0) << "lens at " << cx << "," << cy;
  EXPECT_GT(radius, 0.05 * 480);
  EXPECT_LT(radius, 0.6 * 480);

  // The head: lit pixels fill the middle of the view, with background around.
  Stats centre = annulus(im, 320, 240, 0, 60);
  EXPECT_GT(centre.litShare(), 0.8) << "head not visible in the middle";
  Stats whole = annulus(im, 320, 240, 0, 1e9);
  EXPECT_GT(whole.litShare(), 0.1);
  EXPECT_LT(whole.litShare(), 0.9);

  // The lens: inside, only bone (grey-white, hardly any reddish pixel); outside, the context
  // still shows reddish skin and muscle.
  // (The soft border blends the lens into the context over the outer 10 % of the radius.)
  Stats inside = annulus(im, cx, cy, 0, radius * 0.85);
  Stats outside = annulus(im, cx, cy, radius + 4, 1e9);
  std::printf("lens at (%.1f, %.1f) r %.1f; inside: lit %.0f red share %.3f; outside: lit %.0f red share %.3f\n", cx,
              cy, radius, inside.lit, inside.redShare(), outside.lit, outside.redShare());
  EXPECT_GT(inside.lit, 2000);
  EXPECT_GT(outside.lit, 2000);
  // Measured: inside 0.03, outside 0.27. Without the lens the face would be skin-red inside too.
  EXPECT_LT(inside.redShare(), 0.08);
  EXPECT_GT(outside.redShare(), 0.15);
  EXPECT_GT(outside.redShare(), 4 * inside.redShare());
}

bool isCrosshair(const Rgba8& p) { return p.g > 180 && p.r < 140 && p.b < 170 && p.g - p.r > 80; }

// The quad layout: the crosshair goes through the cursor in every slice pane (where the viewer
// core's frames put it), and the 3D pane shows the head. The cursor starts at the volume's
// centre; the panes are the hidden-UI window split in four.
TEST(ViewerWindow, QuadLayoutCrosshairAtTheCursorInEveryPane) {
  const fs::path ct = dataPath("ct/invesalius_cranium0051_head_ct_hu.nii.gz");
  LL_REQUIRE_DATA(ct);
  if (!displayPrefix()) GTEST_SKIP() << "no display: DISPLAY is unset and xvfb-run is not installed";
  const fs::path out = scratchDir() / "quad.png";
  CliResult r = runView(ct.string() + " --layout quad --screenshot " + out.string() +
                        " --exit-after-frames 6 --size 801x601 --hide-ui --leap-url off");
  if (r.code == 3) GTEST_SKIP() << "no window could be opened (no OpenGL 3.3 display): " << r.out;
  ASSERT_EQ(r.code, 0) << r.out;
  Image im = io::readPng(out);
  Volume vol = io::readVolume(ct);
  const Box b = vol.worldBounds();
  const app::PaneLayout panes = app::layoutPanes(app::Layout::Quad, app::PaneRect{0, 0, 801, 601});
  for (int a = 0; a < app::kSliceAxes; ++a) {
    const app::SliceFrame f =
        app::sliceFrame(app::SliceAxis(a), app::Convention::Radiological, b, b.center(), panes.pane[a]);
    double cx, cy;
    f.paneAt(b.center(), cx, cy);
    // The vertical line: crosshair pixels in column floor(cx) (+-1) along the pane's height.
    int vertical = 0, horizontal = 0;
    for (int y = int(f.pane.y) + 30; y < int(f.pane.y + f.pane.h) - 30; ++y)
      for (int dx = -1; dx <= 1; ++dx) vertical += isCrosshair(im.at(int(cx) + dx, y)) ? 1 : 0;
    for (int x = int(f.pane.x) + 30; x < int(f.pane.x + f.pane.w) - 30; ++x)
      for (int dy = -1; dy <= 1; ++dy) horizontal += isCrosshair(im.at(x, int(cy) + dy)) ? 1 : 0;
    EXPECT_GT(vertical, 0.8 * (f.pane.h - 60)) << app::sliceAxisName(app::SliceAxis(a));
    EXPECT_GT(horizontal, 0.8 * (f.pane.w - 60)) << app::sliceAxisName(app::SliceAxis(a));
  }
  // The slices show the head (lit pixels around the cursor), the 3D pane too.
  const app::PaneRect& p3 = panes.pane[app::kPane3d];
  Stats head = annulus(im, p3.x + 0.5 * p3.w, p3.y + 0.5 * p3.h, 0, 40);
  EXPECT_GT(head.litShare(), 0.8);
  const app::PaneRect& ax = panes.pane[int(app::SliceAxis::Axial)];
  EXPECT_GT(annulus(im, ax.x + 0.5 * ax.w, ax.y + 0.5 * ax.h, 5, 60).litShare(), 0.8);
}

// The lens outline's centre and radius, fitted to the outline pixels inside a rectangle (the
// 3D pane: the slice panes draw lens footprints in the same yellow). A least-squares circle
// (Kasa's algebraic fit: x^2 + y^2 + D x + E y + F = 0), not the pixels' mean: the outline's
// anti-aliased pixels pass the colour test more often over the lit head than over the background.
struct CircleFit {
  double cx = 0, cy = 0, radius = 0, n = 0;
};
CircleFit fitOutline(const Image& im, const app::PaneRect& r) {
  CircleFit f;
  const int x0 = int(std::ceil(r.x)), y0 = int(std::ceil(r.y));
  const int x1 = std::min(im.width(), int(r.x + r.w)), y1 = std::min(im.height(), int(r.y + r.h));
  // Normal equations of the linear least-squares problem in (D, E, F).
  double a[3][4] = {};
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      if (isOutline(im.at(x, y))) {
        const double px = x + 0.5, py = y + 0.5, row[3] = {px, py, 1.0}, rhs = -(px * px + py * py);
        for (int i = 0; i < 3; ++i) {
          for (int j = 0; j < 3; ++j) a[i][j] += row[i] * row[j];
          a[i][3] += row[i] * rhs;
        }
        ++f.n;
      }
  if (f.n < 3) return f;
  for (int c = 0; c < 3; ++c)  // Gauss-Jordan (the matrix is symmetric positive definite)
    for (int r2 = 0; r2 < 3; ++r2) {
      if (r2 == c) continue;
      const double k = a[r2][c] / a[c][c];
      for (int j = 0; j < 4; ++j) a[r2][j] -= k * a[c][j];
    }
  const double D = a[0][3] / a[0][0], E = a[1][3] / a[1][1], F = a[2][3] / a[2][2];
  f.cx = -0.5 * D;
  f.cy = -0.5 * E;
  f.radius = std::sqrt(std::max(0.0, f.cx * f.cx + f.cy * f.cy - F));
  return f;
}

// --lens X,Y,R is in pixels of the 3D view's image in every layout: alone in the window and in
// the quad layout's bottom-right pane, the outline sits at the pane's corner + (X, Y), radius R.
TEST(ViewerWindow, LensPixelsAreThe3dPanesInEveryLayout) {
  const fs::path ct = dataPath("ct/invesalius_cranium0051_head_ct_hu.nii.gz");
  LL_REQUIRE_DATA(ct);
  if (!displayPrefix()) GTEST_SKIP() << "no display: DISPLAY is unset and xvfb-run is not installed";
  for (app::Layout layout : {app::Layout::ThreeD, app::Layout::Quad}) {
    const std::string name = layout == app::Layout::Quad ? "quad" : "3d";
    const fs::path out = scratchDir() / ("lens_" + name + ".png");
    CliResult r = runView(ct.string() + " --layout " + name + " --lens 150,110,60 --screenshot " + out.string() +
                          " --exit-after-frames 6 --size 640x480 --hide-ui --leap-url off");
    if (r.code == 3) GTEST_SKIP() << "no window could be opened (no OpenGL 3.3 display): " << r.out;
    ASSERT_EQ(r.code, 0) << r.out;
    const Image im = io::readPng(out);
    const app::PaneRect p3 = app::layoutPanes(layout, app::PaneRect{0, 0, 640, 480}).pane[app::kPane3d];
    const CircleFit f = fitOutline(im, p3);
    ASSERT_GT(f.n, 150) << name << ": no lens outline in the 3D pane";
    std::printf("%s: pane at (%.1f, %.1f); lens at (%.1f, %.1f) r %.1f\n", name.c_str(), p3.x, p3.y, f.cx, f.cy,
                f.radius);
    EXPECT_NEAR(f.cx - p3.x, 150.0, 2.0) << name;
    EXPECT_NEAR(f.cy - p3.y, 110.0, 2.0) << name;
    EXPECT_NEAR(f.radius, 60.0, 2.5) << name;
  }
}

bool isClipOutline(const Rgba8& p) { return p.b > 150 && p.g > 120 && p.r < 130 && p.b - p.r > 60; }

// The clip tool (--clip-drag: key k and a drag, scripted): the plane comes on facing the view
// through the head's centre, cutting away the near half, and its outline (the plane's cut
// through the volume box, cyan) is drawn over the 3D view around the head. Dragging up pushes
// the plane away from the viewer: under perspective its outline shrinks.
TEST(ViewerWindow, ClipToolDragPushesThePlaneAway) {
  const fs::path ct = dataPath("ct/invesalius_cranium0051_head_ct_hu.nii.gz");
  LL_REQUIRE_DATA(ct);
  if (!displayPrefix()) GTEST_SKIP() << "no display: DISPLAY is unset and xvfb-run is not installed";
  int width[2] = {0, 0};
  for (int i = 0; i < 2; ++i) {
    const std::string dy = i == 0 ? "0" : "-60";
    const fs::path out = scratchDir() / ("clip" + dy + ".png");
    CliResult r = runView(ct.string() + " --clip-drag 0," + dy + " --screenshot " + out.string() +
                          " --exit-after-frames 6 --size 640x480 --hide-ui --leap-url off");
    if (r.code == 3) GTEST_SKIP() << "no window could be opened (no OpenGL 3.3 display): " << r.out;
    ASSERT_EQ(r.code, 0) << r.out;
    const Image im = io::readPng(out);
    int n = 0, x0 = im.width(), x1 = 0, y0 = im.height(), y1 = 0;
    for (int y = 0; y < im.height(); ++y)
      for (int x = 0; x < im.width(); ++x)
        if (isClipOutline(im.at(x, y))) {
          ++n;
          x0 = std::min(x0, x);
          x1 = std::max(x1, x);
          y0 = std::min(y0, y);
          y1 = std::max(y1, y);
        }
    std::printf("drag 0,%s: clip outline %d pixels over x %d..%d, y %d..%d\n", dy.c_str(), n, x0, x1, y0, y1);
    ASSERT_GT(n, 300) << "no clip plane outline";
    // The box's cut facing the viewer: a rectangle around the view's middle.
    EXPECT_GT(x1 - x0, 150);
    EXPECT_GT(y1 - y0, 150);
    EXPECT_LT(x0, 320);
    EXPECT_GT(x1, 320);
    EXPECT_GT(annulus(im, 320, 240, 0, 40).litShare(), 0.5) << "the head behind the plane is gone";
    width[i] = x1 - x0;
  }
  EXPECT_LT(width[1], width[0] - 4) << "the dragged plane did not move away";
}

// A file that cannot be read, dropped on the window: a message, and the viewer keeps running
// to the last frame (exit 0, the screenshot written), still showing the volume it had.
TEST(ViewerWindow, BadDroppedFileShowsAMessageAndKeepsRunning) {
  const fs::path ct = dataPath("ct/invesalius_cranium0051_head_ct_hu.nii.gz");
  LL_REQUIRE_DATA(ct);
  if (!displayPrefix()) GTEST_SKIP() << "no display: DISPLAY is unset and xvfb-run is not installed";
  const fs::path dir = scratchDir();
  const fs::path bad = dir / "dropped_bad.nii";
  std::ofstream(bad) << "not a NIfTI file";
  const fs::path out = dir / "dropped.png";
  ::setenv("XDG_CONFIG_HOME", (dir / "xdg").c_str(), 1);
  CliResult r = runView(ct.string() + " --drop " + bad.string() + " --screenshot " + out.string() +
                        " --exit-after-frames 8 --size 640x480 --hide-ui --leap-url off");
  ::unsetenv("XDG_CONFIG_HOME");
  if (r.code == 3) GTEST_SKIP() << "no window could be opened (no OpenGL 3.3 display): " << r.out;
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("cannot open " + bad.string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("NIfTI"), std::string::npos) << r.out;
  ASSERT_TRUE(fs::exists(out));
  // The message box (dark red) is in the window, and the head is still shown under it.
  Image im = io::readPng(out);
  EXPECT_GT(messageBoxPixels(im), 2000) << "no message box";
  EXPECT_GT(annulus(im, 320, 300, 0, 50).litShare(), 0.8);
  // The recent-files list got the volume that was opened, not the bad file.
  std::ifstream recent(dir / "xdg" / "layerlens" / "recent-files.txt");
  std::string first;
  std::getline(recent, first);
  EXPECT_EQ(fs::path(first).filename(), ct.filename());
}

// A volume dropped on the window whose renderers do not fit --mem-cap-gib (its voxels do): the
// message box, the viewer keeps running and still shows the volume it had.
TEST(ViewerWindow, DroppedVolumeOverTheMemoryCapKeepsThePreviousOne) {
  if (!displayPrefix()) GTEST_SKIP() << "no display: DISPLAY is unset and xvfb-run is not installed";
  const fs::path dir = scratchDir();
  const fs::path small = headPhantom(dir / "head48.nii", 48);  // 221 KiB: two renderers fit in 40 MiB
  const fs::path big = headPhantom(dir / "head160.nii", 160);  // 7.8 MiB: read, not rendered, within 40 MiB
  const fs::path out = dir / "capped.png";
  ::setenv("XDG_CONFIG_HOME", (dir / "xdg").c_str(), 1);
  CliResult r = runView(small.string() + " --drop " + big.string() + " --mem-cap-gib " + gibArg(40 << 20) +
                        " --screenshot " + out.string() + " --exit-after-frames 8 --size 640x480 --hide-ui --leap-url off");
  ::unsetenv("XDG_CONFIG_HOME");
  if (r.code == 3) GTEST_SKIP() << "no window could be opened (no OpenGL 3.3 display): " << r.out;
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("cannot open " + big.string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the viewer needs "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("), over the memory cap of 40.0 MiB (--mem-cap-gib)"), std::string::npos) << r.out;
  ASSERT_TRUE(fs::exists(out));
  Image im = io::readPng(out);
  EXPECT_GT(messageBoxPixels(im), 2000) << "no message box";
  EXPECT_GT(annulus(im, 320, 300, 0, 40).litShare(), 0.8) << "the first phantom is no longer shown";
}

#else

TEST(ViewerWindow, ReplayScreenshotShowsHeadAndLens) { GTEST_SKIP() << "layerlens-viewer was not built"; }

#endif

}  // namespace
}  // namespace ll::test
