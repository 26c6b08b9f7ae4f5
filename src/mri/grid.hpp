#pragma once
// Grid<T>: the working image of the MRI pipeline. A dense x-fastest array on the input's own
// voxel grid plus the voxel size in mm. The algorithms work in "grid millimetres"
// (p_mm = (i*sx, j*sy, k*sz)), which is the input's voxel frame scaled to mm: distances,
// radii and smoothing kernels given in mm therefore mean mm on anisotropic inputs too.
// Anatomical directions (superior, ...) come from worldFromVoxel, never from the axis order.
#include <cstdint>
#include <vector>

#include "core/math.hpp"
#include "core/volume.hpp"

namespace ll::mri {

template <class T>
struct Grid {
  Dims dims{};
  Vec3 spacing{1, 1, 1};  // mm per voxel along i, j, k
  std::vector<T> v;

  Grid() = default;
  Grid(Dims d, Vec3 s, T fill = T{}) : dims(d), spacing(s), v(std::size_t(d.count()), fill) {}
  template <class U>
  static Grid like(const Grid<U>& o, T fill = T{}) { return Grid(o.dims, o.spacing, fill); }

  std::int64_t nx() const { return dims.x; }
  std::int64_t ny() const { return dims.y; }
  std::int64_t nz() const { return dims.z; }
  std::int64_t size() const { return dims.count(); }
  std::int64_t index(std::int64_t i, std::int64_t j, std::int64_t k) const { return (k * dims.y + j) * dims.x + i; }
  T& operator()(std::int64_t i, std::int64_t j, std::int64_t k) { return v[std::size_t(index(i, j, k))]; }
  const T& operator()(std::int64_t i, std::int64_t j, std::int64_t k) const { return v[std::size_t(index(i, j, k))]; }
  T& operator[](std::int64_t n) { return v[std::size_t(n)]; }
  const T& operator[](std::int64_t n) const { return v[std::size_t(n)]; }
  bool inside(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < dims.x && j < dims.y && k < dims.z;
  }
  double voxelVolumeMm3() const { return spacing.x * spacing.y * spacing.z; }
};

using FloatGrid = Grid<float>;
using MaskGrid = Grid<std::uint8_t>;

// Trilinear sample at a point in grid millimetres; outside the grid the nearest edge value.
float sampleMm(const FloatGrid& g, Vec3 pMm);

// Real values of a Volume (slope/intercept applied) as floats; NaNs are kept.
FloatGrid toFloatGrid(const Volume& vol);
// A Volume on `like`'s grid and geometry holding g converted to `type` (values rounded and
// clamped for integer types; slope 1, intercept 0).
template <class T>
Volume toVolume(const Grid<T>& g, const Volume& like, VoxelType type);

// 1 where the real value is > threshold, else 0 (a brain mask or a thresholded prior).
MaskGrid maskAbove(const Volume& vol, double threshold);
// Integer labels (FAST: 0 background, 1 CSF, 2 GM, 3 WM) stored in any voxel type: values
// rounded and clamped to 0..255.
MaskGrid labelMapOf(const Volume& vol);
// A label map resampled onto `like`'s grid: each voxel of `like` takes the label of the nearest
// label voxel at the same world position (FAST's labels and FSL's brain are stored with
// different axis orders). Positions outside the label volume and labels outside
// [1, maxLabel] are 0.
MaskGrid labelsOnGrid(const Volume& labels, const Volume& like, std::uint8_t maxLabel = 3);

}  // namespace ll::mri
