// The viewer in a real window: `layerlens view CT --replay REC --screenshot out.png
// --exit-after-frames N` under the current display or xvfb-run, then the PNG is checked by pixel
// statistics (the head fills the view; the lens outline is there and the image inside the lens
// differs from the context around it). Skips, saying why, when no display can be had.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "io/png.hpp"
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

#ifdef LAYERLENS_HAVE_VIEWER

TEST(ViewCommand, BadInputIsExit2BeforeAnyWindow) {
  CliResult r = runCli("view /no/such/volume.nii.gz --exit-after-frames 1");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("/no/such/volume.nii.gz"), std::string::npos) << r.out;
  r = runCli("view x.nii.gz --size 12");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--size"), std::string::npos) << r.out;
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

#else

TEST(ViewerWindow, ReplayScreenshotShowsHeadAndLens) { GTEST_SKIP() << "layerlens-viewer was not built"; }

#endif

}  // namespace
}  // namespace ll::test
