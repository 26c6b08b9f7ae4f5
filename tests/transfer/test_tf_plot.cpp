// The `tf show --plot` picture: bands in their colours over the log histogram, text drawn.
#include <gtest/gtest.h>

#include <random>

#include "io/png.hpp"
#include "support/test_data.hpp"
#include "transfer/tf_io.hpp"
#include "transfer/tf_plot.hpp"

namespace ll {
namespace {

TEST(TfPlot, DrawsBandsOverTheHistogram) {
  TransferFunction tf = loadTransferFunction("ct-head");
  // A CT-like histogram: air spike, soft-tissue peak, flat bone tail.
  Histogram h;
  h.lo = -1024;
  h.hi = 3072;
  h.counts.assign(512, 0);
  for (std::size_t b = 0; b < h.counts.size(); ++b) {
    double c = h.binCenter(b);
    h.counts[b] = std::uint64_t(2e6 * std::exp(-0.5 * std::pow((c + 1010) / 15, 2)) +
                                7e5 * std::exp(-0.5 * std::pow((c - 25) / 25, 2)) + (c > 200 && c < 1800 ? 8000 : 10));
  }
  TfPlotOptions o;
  Image im = plotTransferFunction(tf, &h, o);
  ASSERT_EQ(im.width(), o.width);
  ASSERT_EQ(im.height(), o.height);
  auto path = test::scratchDir() / "ct-head-plot.png";
  io::writePng(im, path);
  // Histogram grey exists; the bone band's fill (ivory over white/grey) and the muscle band's
  // reddish fill exist; text pixels (near black) exist.
  int grey = 0, red = 0, dark = 0;
  for (int y = 0; y < im.height(); ++y)
    for (int x = 0; x < im.width(); ++x) {
      Rgba8 p = im.at(x, y);
      if (p.r == 200 && p.g == 200 && p.b == 200) ++grey;
      if (p.r > p.g + 40 && p.r > p.b + 40) ++red;
      if (p.r < 60 && p.g < 60 && p.b < 60) ++dark;
    }
  EXPECT_GT(grey, 1000);
  EXPECT_GT(red, 200);
  EXPECT_GT(dark, 500);
  // The soft-tissue peak is the highest histogram column after the air spike: check that the
  // column at 25 HU is grey higher up than at 1000 HU.
  auto colTop = [&](float v) {
    int x = 56 + int((v + 1024) / 4096.f * (im.width() - 56 - 44));
    for (int y = 0; y < im.height(); ++y) {
      Rgba8 p = im.at(x, y);
      if (p.r == p.g && p.g == p.b && p.r >= 150 && p.r <= 210) return y;
    }
    return im.height();
  };
  EXPECT_LT(colTop(25), colTop(1000));
}

TEST(TfPlot, TextUsesTheBitmapFont) {
  Image im(100, 20, Rgba8{255, 255, 255, 255});
  drawText(im, 2, 2, "-10.5", Rgba8{0, 0, 0, 255});
  int dark = 0;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 100; ++x) dark += im.at(x, y).r == 0;
  // '-' 5 + '1' 10 + '0' 19 + '.' 4 + '5' 17 pixels.
  EXPECT_EQ(dark, 5 + 10 + 19 + 4 + 17);
  EXPECT_EQ(textWidth("-10.5"), 30);
}

}  // namespace
}  // namespace ll
