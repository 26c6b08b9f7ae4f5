#include "mri/qc_image.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "mri/stats.hpp"

namespace ll::mri {
namespace {

// For world axis w (0 = R, 1 = A, 2 = S): the voxel axis pointing most along it and the sign.
struct AxisMap {
  int axis = 0;
  int sign = 1;
};

std::array<AxisMap, 3> worldAxes(const Mat4& w) {
  std::array<AxisMap, 3> m{};
  std::array<bool, 3> used{};
  for (int wa = 0; wa < 3; ++wa) {
    double best = -1;
    for (int va = 0; va < 3; ++va) {
      if (used[std::size_t(va)]) continue;
      Vec3 c = normalize(w.column(va));
      double x = std::fabs(c[wa]);
      if (x > best) { best = x; m[std::size_t(wa)] = {va, c[wa] >= 0 ? 1 : -1}; }
    }
    used[std::size_t(m[std::size_t(wa)].axis)] = true;
  }
  return m;
}

}  // namespace

Image makeQcImage(const FloatGrid& img, const MaskGrid& mask, const MaskGrid& labels, const Mat4& wfv,
                  const QcOptions& o) {
  const auto ax = worldAxes(wfv);
  // Centre: the mask's centroid (voxels), else the grid centre.
  double cx = 0, cy = 0, cz = 0, cn = 0;
  for (std::int64_t k = 0; k < img.nz(); ++k)
    for (std::int64_t j = 0; j < img.ny(); ++j)
      for (std::int64_t i = 0; i < img.nx(); ++i)
        if (mask(i, j, k)) { cx += double(i); cy += double(j); cz += double(k); cn += 1; }
  std::array<std::int64_t, 3> centre = cn > 0 ? std::array<std::int64_t, 3>{std::int64_t(cx / cn), std::int64_t(cy / cn), std::int64_t(cz / cn)}
                                              : std::array<std::int64_t, 3>{img.nx() / 2, img.ny() / 2, img.nz() / 2};
  std::vector<float> vals;
  for (std::int64_t n = 0; n < img.size(); n += 3)
    if (img[n] > 0) vals.push_back(img[n]);
  auto p = vals.empty() ? std::vector<double>{0, 1} : percentiles(vals, {0.5, 99.5});
  const double lo = p[0], hi = p[1] > p[0] ? p[1] : p[0] + 1;
  const bool haveLabels = labels.dims == img.dims;

  // Panels: (horizontal world axis, its direction on screen, vertical world axis, fixed world axis).
  struct Panel { int h, v, fixed; int hDir; };
  const std::array<Panel, 3> panels{{{1, 2, 0, 1}, {0, 2, 1, 1}, {0, 1, 2, 1}}};  // sagittal, coronal, axial
  const double extentMax = std::max({double(img.nx()) * img.spacing.x, double(img.ny()) * img.spacing.y,
                                     double(img.nz()) * img.spacing.z});
  const double pxPerMm = double(o.panelPixels) / extentMax;
  struct Rendered { int w, h; std::vector<Rgba8> px; std::vector<std::uint8_t> in; };
  std::vector<Rendered> out;
  for (const Panel& pn : panels) {
    const AxisMap H = ax[std::size_t(pn.h)], V = ax[std::size_t(pn.v)], F = ax[std::size_t(pn.fixed)];
    const int nh = int(img.dims[H.axis]), nv = int(img.dims[V.axis]);
    const double sh = img.spacing[H.axis], sv = img.spacing[V.axis];
    Rendered r;
    r.w = std::max(1, int(std::lround(nh * sh * pxPerMm)));
    r.h = std::max(1, int(std::lround(nv * sv * pxPerMm)));
    r.px.assign(std::size_t(r.w * r.h), Rgba8{0, 0, 0, 255});
    r.in.assign(std::size_t(r.w * r.h), 0);
    for (int y = 0; y < r.h; ++y)
      for (int x = 0; x < r.w; ++x) {
        // Screen x grows toward +H world, screen y grows toward -V world (superior/anterior up).
        int a = std::min(nh - 1, int((x + 0.5) / (sh * pxPerMm)));
        int b = std::min(nv - 1, int((r.h - 1 - y + 0.5) / (sv * pxPerMm)));
        std::array<std::int64_t, 3> idx = centre;
        idx[std::size_t(H.axis)] = H.sign > 0 ? a : nh - 1 - a;
        idx[std::size_t(V.axis)] = V.sign > 0 ? b : nv - 1 - b;
        (void)F;
        const std::int64_t n = img.index(idx[0], idx[1], idx[2]);
        double g = std::clamp((double(img[n]) - lo) / (hi - lo), 0.0, 1.0) * 255.0;
        double rr = g, gg = g, bb = g;
        if (haveLabels && labels[n]) {
          static constexpr std::array<std::array<double, 3>, 4> col{{{0, 0, 0}, {40, 110, 255}, {40, 220, 60}, {255, 230, 40}}};
          const auto& c = col[std::size_t(std::min<int>(labels[n], 3))];
          const double al = o.labelAlpha;
          rr = (1 - al) * rr + al * c[0];
          gg = (1 - al) * gg + al * c[1];
          bb = (1 - al) * bb + al * c[2];
        }
        r.px[std::size_t(y * r.w + x)] = Rgba8{std::uint8_t(rr), std::uint8_t(gg), std::uint8_t(bb), 255};
        r.in[std::size_t(y * r.w + x)] = mask[n] ? 1 : 0;
      }
    // Mask outline: inside pixels with an outside 4-neighbour.
    for (int y = 0; y < r.h; ++y)
      for (int x = 0; x < r.w; ++x) {
        if (!r.in[std::size_t(y * r.w + x)]) continue;
        bool edge = x == 0 || y == 0 || x == r.w - 1 || y == r.h - 1 || !r.in[std::size_t(y * r.w + x - 1)] ||
                    !r.in[std::size_t(y * r.w + x + 1)] || !r.in[std::size_t((y - 1) * r.w + x)] ||
                    !r.in[std::size_t((y + 1) * r.w + x)];
        if (edge) r.px[std::size_t(y * r.w + x)] = Rgba8{255, 40, 40, 255};
      }
    out.push_back(std::move(r));
  }
  const int gap = 4;
  int W = gap, Hh = 0;
  for (const auto& r : out) { W += r.w + gap; Hh = std::max(Hh, r.h); }
  Image im(W, Hh + 2 * gap, Rgba8{0, 0, 0, 255});
  int x0 = gap;
  for (const auto& r : out) {
    for (int y = 0; y < r.h; ++y)
      for (int x = 0; x < r.w; ++x) im.at(x0 + x, gap + y) = r.px[std::size_t(y * r.w + x)];
    x0 += r.w + gap;
  }
  return im;
}

}  // namespace ll::mri
