#include "transfer/tf_plot.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <string>

namespace ll {

namespace {

// 5x7 glyphs, one byte per row, bit 4 = leftmost pixel. A tiny font is enough for tick labels
// and band names; pulling in FreeType for that would cost more than it gives.
struct Glyph {
  char c;
  unsigned char rows[7];
};
constexpr Glyph kFont[] = {
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}}, {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}}, {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}}, {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}}, {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}}, {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}}, {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}},
    {':', {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00}}, {'/', {0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00}},
    {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}}, {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
    {'_', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1F}}, {'+', {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00}},
    {'=', {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00}}, {',', {0x00, 0x00, 0x00, 0x00, 0x0C, 0x04, 0x08}},
    {'A', {0x0E, 0x11, 0x11, 0x11, 0x1F, 0x11, 0x11}}, {'B', {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E}},
    {'C', {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E}}, {'D', {0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C}},
    {'E', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F}}, {'F', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10}},
    {'G', {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F}}, {'H', {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
    {'I', {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}}, {'J', {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C}},
    {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}}, {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F}},
    {'M', {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11}}, {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}},
    {'O', {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}}, {'P', {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10}},
    {'Q', {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D}}, {'R', {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11}},
    {'S', {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E}}, {'T', {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
    {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}}, {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04}},
    {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A}}, {'X', {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11}},
    {'Y', {0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04}}, {'Z', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F}},
};

const Glyph* glyph(char c) {
  c = char(std::toupper(static_cast<unsigned char>(c)));
  for (const Glyph& g : kFont)
    if (g.c == c) return &g;
  return nullptr;
}

void blend(Image& im, int x, int y, Rgba8 c, float a) {
  if (x < 0 || y < 0 || x >= im.width() || y >= im.height()) return;
  Rgba8& p = im.at(x, y);
  p.r = std::uint8_t(std::lround(p.r + (c.r - p.r) * a));
  p.g = std::uint8_t(std::lround(p.g + (c.g - p.g) * a));
  p.b = std::uint8_t(std::lround(p.b + (c.b - p.b) * a));
  p.a = 255;
}

void line(Image& im, double x0, double y0, double x1, double y1, Rgba8 c, float a = 1.f) {
  int n = int(std::ceil(std::max(std::fabs(x1 - x0), std::fabs(y1 - y0)))) + 1;
  for (int i = 0; i <= n; ++i) {
    double t = double(i) / n;
    blend(im, int(std::lround(x0 + (x1 - x0) * t)), int(std::lround(y0 + (y1 - y0) * t)), c, a);
  }
}

Rgba8 to8(float r, float g, float b) {
  auto q = [](float v) { return std::uint8_t(std::lround(std::clamp(v, 0.f, 1.f) * 255.f)); };
  return Rgba8{q(r), q(g), q(b), 255};
}

std::string fmtTick(double v, double step) {
  char buf[32];
  int decimals = 0;  // as many as the step needs to be exact (0.25 -> 2)
  while (decimals < 6 && std::fabs(std::round(step * std::pow(10.0, decimals)) - step * std::pow(10.0, decimals)) > 1e-6)
    ++decimals;
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  if (s == "-0") s = "0";
  return s;
}

double niceStep(double span, int targetTicks) {
  double raw = span / std::max(1, targetTicks);
  double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

}  // namespace

int textWidth(const std::string& text, int scale) { return int(text.size()) * 6 * scale; }

void drawText(Image& im, int x, int y, const std::string& text, Rgba8 color, int scale) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const Glyph* g = glyph(text[i]);
    if (!g) continue;
    for (int row = 0; row < 7; ++row)
      for (int col = 0; col < 5; ++col)
        if (g->rows[row] & (0x10 >> col))
          for (int sy = 0; sy < scale; ++sy)
            for (int sx = 0; sx < scale; ++sx)
              blend(im, x + (int(i) * 6 + col) * scale + sx, y + row * scale + sy, color, 1.f);
  }
}

Image plotTransferFunction(const TransferFunction& tf, const Histogram* hist, const TfPlotOptions& o) {
  Image im(o.width, o.height, Rgba8{255, 255, 255, 255});
  const int left = 56, right = 44, top = 14, bottom = 34;
  const int legendH = 12 * int(tf.bands.size()) + 8;
  const int x0 = left, x1 = o.width - right, y0 = top + legendH, y1 = o.height - bottom;
  if (x1 - x0 < 50 || y1 - y0 < 40) return im;

  float lo, hi;
  tf.support(lo, hi);
  if (hist && hist->hi > hist->lo) {
    lo = float(hist->lo), hi = float(hist->hi);
  } else {
    float pad = std::max(1e-3f, 0.1f * (hi - lo));
    lo -= pad, hi += pad;
  }
  if (o.lo) lo = *o.lo;
  if (o.hi) hi = *o.hi;
  if (!(hi > lo)) hi = lo + 1;
  auto X = [&](double v) { return x0 + (v - lo) / (hi - lo) * (x1 - x0); };
  auto V = [&](int px) { return lo + (double(px) - x0 + 0.5) / (x1 - x0) * (hi - lo); };
  auto Y = [&](double frac) { return y1 - frac * (y1 - y0); };

  // Histogram: log(1 + count), re-binned to pixel columns.
  if (hist && !hist->counts.empty()) {
    std::vector<double> col(std::size_t(x1 - x0), 0.0);
    for (std::size_t b = 0; b < hist->counts.size(); ++b) {
      double px = X(hist->binCenter(b)) - x0;
      if (px < 0 || px >= double(col.size())) continue;
      col[std::size_t(px)] += double(hist->counts[b]);
    }
    // Columns narrower than a bin get the bin's count spread (fill the gaps).
    for (std::size_t i = 1; i < col.size(); ++i)
      if (col[i] == 0 && hist->binWidth() > (hi - lo) / (x1 - x0)) col[i] = col[i - 1];
    double mx = 0;
    for (double c : col) mx = std::max(mx, std::log1p(c));
    if (mx > 0)
      for (std::size_t i = 0; i < col.size(); ++i) {
        double f = std::log1p(col[i]) / mx;
        for (int y = int(std::lround(Y(f))); y <= y1; ++y) blend(im, x0 + int(i), y, Rgba8{200, 200, 200, 255}, 1.f);
      }
  }

  // Bands: weight curves filled at low alpha, outlined in a darker shade of the band colour.
  for (const Band& band : tf.bands) {
    const Trapezoid& t = band.shape;
    Rgba8 fill = to8(t.r, t.g, t.b);
    Rgba8 edge = to8(t.r * 0.6f, t.g * 0.6f, t.b * 0.6f);
    double prevY = -1;
    for (int px = x0; px < x1; ++px) {
      double w = trapezoidWeight(t, float(V(px)));
      double y = Y(w * 0.92);
      if (w > 0)
        for (int yy = int(std::lround(y)); yy <= y1; ++yy) blend(im, px, yy, fill, 0.35f);
      if (prevY >= 0 && (w > 0 || prevY < y1)) line(im, px - 1, prevY, px, y, edge);
      prevY = y;
    }
  }
  // Combined opacity (right axis).
  {
    std::vector<Trapezoid> s = tf.shapes();
    double prev = -1;
    for (int px = x0; px < x1; ++px) {
      double a = evaluateTrapezoids(s.data(), int(s.size()), tf.mode, float(V(px))).a;
      double y = Y(a);
      if (prev >= 0) line(im, px - 1, prev, px, y, Rgba8{0, 0, 0, 255});
      prev = y;
    }
  }

  // Axes, ticks and labels.
  const Rgba8 ink{30, 30, 30, 255};
  line(im, x0, y1, x1, y1, ink);
  line(im, x0, y0, x0, y1, ink);
  line(im, x1, y0, x1, y1, ink);
  double step = niceStep(hi - lo, 10);
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) {
    double x = X(v);
    line(im, x, y1, x, y1 + 4, ink);
    std::string s = fmtTick(v, step);
    drawText(im, int(std::lround(x)) - textWidth(s) / 2, y1 + 7, s, ink);
  }
  for (int k = 0; k <= 4; ++k) {
    double y = Y(k / 4.0);
    line(im, x1, y, x1 + 4, y, ink);
    std::string s = fmtTick(k / 4.0, 0.25);
    drawText(im, x1 + 7, int(std::lround(y)) - 3, s, ink);
  }
  drawText(im, o.width - textWidth("OPACITY") - 2, y0 - 20, "OPACITY", ink);
  drawText(im, 4, y0 + 2, "LOG", Rgba8{120, 120, 120, 255});
  drawText(im, 4, y0 + 12, "COUNT", Rgba8{120, 120, 120, 255});
  std::string units = tf.units == TfUnits::Data ? "VALUE" : (tf.units == TfUnits::Fraction ? "FRACTION" : "PERCENTILE");
  drawText(im, (x0 + x1) / 2 - textWidth(units) / 2, y1 + 20, units, ink);

  // Legend: swatch, name, peak opacity and the four corners.
  int ly = top;
  drawText(im, x0, ly - 12 < 0 ? 0 : ly - 12, tf.name + "  (" + (tf.mode == TfMode::Disjoint ? "DISJOINT" : tf.mode == TfMode::Max ? "MAX" : "OVERLAPPING") + ")", ink);
  for (const Band& band : tf.bands) {
    const Trapezoid& t = band.shape;
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 14; ++x) blend(im, x0 + 200 + x, ly + y, to8(t.r * 0.85f, t.g * 0.85f, t.b * 0.85f), 1.f);
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s  A=%g  (%g, %g, %g, %g)", band.name.c_str(), double(t.opacity), double(t.b0),
                  double(t.b1), double(t.b2), double(t.b3));
    drawText(im, x0 + 220, ly, buf, ink);
    ly += 12;
  }
  return im;
}

}  // namespace ll
