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

CliResult runView(const std::string& args) {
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

struct Stats {
  double mean = 0;   // mean luminance
  double lit = 0;    // share of pixels brighter than the background
  double r = 0, g = 0, b = 0;
};

Stats disc(const Image& im, double cx, double cy, double r0, double r1) {
  Stats s;
  double n = 0;
  for (int y = 0; y < im.height(); ++y)
    for (int x = 0; x < im.width(); ++x) {
      double d = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
      if (d < r0 || d >= r1) continue;
      const Rgba8& p = im.at(x, y);
      double l = 0.299 * p.r + 0.587 * p.g + 0.114 * p.b;
      s.mean += l;
      s.lit += l > 40 ? 1 : 0;
      s.r += p.r;
      s.g += p.g;
      s.b += p.b;
      ++n;
    }
  if (n > 0) {
    s.mean /= n;
    s.lit /= n;
    s.r /= n;
    s.g /= n;
    s.b /= n;
  }
  return s;
}

TEST(ViewerWindow, ReplayScreenshotShowsHeadAndLens) {
  const fs::path ct = dataPath("ct/invesalius_cranium0051_head_ct_hu.nii.gz");
  const fs::path rec = dataPath("leap/gun.json");
  LL_REQUIRE_DATA(ct);
  LL_REQUIRE_DATA(rec);
  if (!displayPrefix()) GTEST_SKIP() << "no display: DISPLAY is unset and xvfb-run is not installed";
  const fs::path out = scratchDir() / "view.png";
  // Panels hidden: the whole 640x480 window is the render view (the lens outline stays).
  CliResult r = runView(ct.string() + " --replay " + rec.string() + " --screenshot " + out.string() +
                        " --exit-after-frames 30 --size 640x480 --hide-ui --lens 0.5,0.5,0.2");
  if (r.code == 3) GTEST_SKIP() << "no window could be opened (no OpenGL 3.3 display): " << r.out;
  ASSERT_EQ(r.code, 0) << r.out;
  ASSERT_TRUE(fs::exists(out)) << r.out;
  Image im = io::readPng(out);
  ASSERT_EQ(im.width(), 640);
  ASSERT_EQ(im.height(), 480);

  // The lens outline (drawn in yellow 255,230,80 over the image): find it, fit centre and radius.
  double sx = 0, sy = 0, n = 0;
  for (int y = 0; y < im.height(); ++y)
    for (int x = 0; x < im.width(); ++x) {
      const Rgba8& p = im.at(x, y);
      if (p.r > 200 && p.g > 180 && p.b < 140 && p.r - p.b > 100) {
        sx += x + 0.5;
        sy += y + 0.5;
        ++n;
      }
    }
  ASSERT_GT(n, 200) << "no lens outline in the screenshot";
  const double cx = sx / n, cy = sy / n;
  double rr = 0;
  for (int y = 0; y < im.height(); ++y)
    for (int x = 0; x < im.width(); ++x) {
      const Rgba8& p = im.at(x, y);
      if (p.r > 200 && p.g > 180 && p.b < 140 && p.r - p.b > 100) rr += std::hypot(x + 0.5 - cx, y + 0.5 - cy);
    }
  const double radius = rr / n;
  EXPECT_GT(radius, 0.05 * 480);
  EXPECT_LT(radius, 0.6 * 480);

  // The head: most of the central region is lit (not the background).
  Stats centre = disc(im, 320, 240, 0, 150);
  EXPECT_GT(centre.lit, 0.5) << "head not visible: mean " << centre.mean;
  Stats whole = disc(im, 320, 240, 0, 1000);
  EXPECT_GT(whole.lit, 0.2);
  EXPECT_LT(whole.lit, 0.95);  // and there is background around it

  // The lens: inside differs from the ring of context just outside it.
  Stats inside = disc(im, cx, cy, 0, radius - 4);
  Stats ring = disc(im, cx, cy, radius + 4, radius * 1.4);
  double colourDiff = std::abs(inside.r - ring.r) + std::abs(inside.g - ring.g) + std::abs(inside.b - ring.b);
  EXPECT_GT(colourDiff, 15.0) << "inside lens rgb " << inside.r << "," << inside.g << "," << inside.b
                              << " ring " << ring.r << "," << ring.g << "," << ring.b;
}

#else

TEST(ViewerWindow, ReplayScreenshotShowsHeadAndLens) { GTEST_SKIP() << "layerlens-viewer was not built"; }

#endif

}  // namespace
}  // namespace ll::test
