#pragma once
// Small synthetic volumes and helpers for the renderer tests.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <memory>
#include <random>

#include "core/image.hpp"
#include "core/volume.hpp"
#include "transfer/transfer_function.hpp"

namespace ll::test {

inline std::shared_ptr<const Volume> constantVolume(int n, std::uint8_t v, Vec3 spacing = {1, 1, 1}) {
  auto vol = std::make_shared<Volume>(Dims{n, n, n}, VoxelType::UInt8, Mat4::scale(spacing));
  auto* d = vol->dataAs<std::uint8_t>();
  for (std::int64_t i = 0; i < vol->voxelCount(); ++i) d[i] = v;
  return vol;
}

// A ball of radius r (voxels) at the box centre: value = 128 + 40 * (r - distance), clamped to
// 0..255, so the 128 isosurface is the sphere |p - c| = r and trilinear interpolation keeps it.
inline std::shared_ptr<const Volume> sphereVolume(int n, double r, double noise = 0.0, unsigned seed = 1) {
  auto vol = std::make_shared<Volume>(Dims{n, n, n}, VoxelType::UInt8, Mat4::identity());
  auto* d = vol->dataAs<std::uint8_t>();
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, noise > 0 ? noise : 1.0);
  const double c = 0.5 * (n - 1);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        double dist = std::sqrt((i - c) * (i - c) + (j - c) * (j - c) + (k - c) * (k - c));
        double v = 128.0 + 40.0 * (r - dist) + (noise > 0 ? g(rng) : 0.0);
        d[vol->index(i, j, k)] = std::uint8_t(std::lround(std::fmin(255.0, std::fmax(0.0, v))));
      }
  return vol;
}

// A CT-like head phantom: nested ellipsoids ("skin", "bone" shell, "brain") plus noise, int16 HU,
// anisotropic spacing and an LAS-like flipped x axis, so the oblique/flipped path is exercised.
inline std::shared_ptr<const Volume> headPhantom(int nx = 48, int ny = 56, int nz = 40, unsigned seed = 7) {
  Mat4 m = Mat4::scale({-1.2, 1.0, 1.5});
  auto vol = std::make_shared<Volume>(Dims{nx, ny, nz}, VoxelType::Int16, m);
  auto* d = vol->dataAs<std::int16_t>();
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 20.0);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        double x = (i - 0.5 * (nx - 1)) / (0.42 * nx), y = (j - 0.5 * (ny - 1)) / (0.42 * ny),
               z = (k - 0.5 * (nz - 1)) / (0.42 * nz);
        double e = std::sqrt(x * x + y * y + z * z);
        double v = -1000;
        if (e < 1.0) v = 40;       // skin / soft tissue
        if (e < 0.9) v = 1200;     // bone shell
        if (e < 0.8) v = 30;       // brain
        d[vol->index(i, j, k)] = std::int16_t(v + g(rng));
      }
  return vol;
}

inline TransferFunction oneBand(float b0, float b1, float b2, float b3, float r, float g, float b, float a) {
  TransferFunction tf;
  tf.name = "test";
  tf.bands.push_back(Band{"band", Trapezoid{b0, b1, b2, b3, r, g, b, a}});
  return tf;
}

inline TransferFunction ctPhantomTf() {
  TransferFunction tf;
  tf.name = "ct-phantom";
  tf.bands.push_back(Band{"skin", Trapezoid{-600, -400, -150, 200, 0.9f, 0.62f, 0.52f, 0.05f}});
  tf.bands.push_back(Band{"bone", Trapezoid{250, 600, 2000, 3100, 1.f, 0.97f, 0.9f, 0.8f}});
  return tf;
}

struct ImageDiff {
  int maxDiff = 0;
  double meanDiff = 0;
  double badShare = 0;  // share of pixels with a channel difference above `tol`
};

inline ImageDiff compareImages(const Image& a, const Image& b, int tol) {
  ImageDiff r;
  if (a.width() != b.width() || a.height() != b.height()) {
    r.maxDiff = 255;
    r.badShare = 1;
    return r;
  }
  std::size_t bad = 0;
  double sum = 0;
  for (std::size_t i = 0; i < a.pixelCount(); ++i) {
    const Rgba8 p = a.data()[i], q = b.data()[i];
    int d = std::max({std::abs(p.r - q.r), std::abs(p.g - q.g), std::abs(p.b - q.b), std::abs(p.a - q.a)});
    r.maxDiff = std::max(r.maxDiff, d);
    sum += std::abs(p.r - q.r) + std::abs(p.g - q.g) + std::abs(p.b - q.b);
    if (d > tol) ++bad;
  }
  r.meanDiff = sum / (3.0 * double(a.pixelCount()));
  r.badShare = double(bad) / double(a.pixelCount());
  return r;
}

}  // namespace ll::test
