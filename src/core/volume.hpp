#pragma once
// Volume: a 3-D scalar image with geometry. Owns 64-byte aligned voxel memory.
//
// Frames: voxel (i,j,k) is the centre of voxel i,j,k; world is RAS+ millimetres.
// worldFromVoxel maps voxel indices to world. spacing() is the length of its columns.
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/math.hpp"
#include "core/volume_view.hpp"
#include "core/voxel_type.hpp"

namespace ll {

struct Dims {
  std::int64_t x = 0, y = 0, z = 0;
  std::int64_t count() const { return x * y * z; }
  std::int64_t operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  bool operator==(const Dims&) const = default;
};

struct ValueRange {
  double min = 0, max = 0;
};

struct Histogram {
  double lo = 0, hi = 0;             // real-value range covered by the bins
  std::vector<std::uint64_t> counts;  // counts[b] for values in [lo + b*w, lo + (b+1)*w)
  double binWidth() const { return counts.empty() ? 0.0 : (hi - lo) / double(counts.size()); }
  double binCenter(std::size_t b) const { return lo + (double(b) + 0.5) * binWidth(); }
};

// Largest voxel buffer we allocate by default (bytes); readers check before allocating.
inline constexpr std::uint64_t kDefaultMemoryCap = std::uint64_t(8) << 30;

class Volume {
 public:
  Volume() = default;
  // Allocates zeroed memory. Throws InputError when dims are non-positive, their product
  // overflows, or the buffer would exceed memoryCap (checked before allocating).
  Volume(Dims dims, VoxelType type, const Mat4& worldFromVoxel = Mat4::identity(),
         std::uint64_t memoryCap = kDefaultMemoryCap);

  Volume(const Volume&) = delete;
  Volume& operator=(const Volume&) = delete;
  Volume(Volume&&) noexcept = default;
  Volume& operator=(Volume&&) noexcept = default;
  Volume clone() const;
  // A Volume over voxel memory it does not own (a numpy array, a memory map): nothing is copied;
  // `owner` keeps `data` alive as long as this Volume (or the one it is moved into). `data` holds
  // dims.count() voxels of `type`, x fastest, and need not be 64-byte aligned. Throws InputError
  // like the allocating constructor.
  static Volume borrow(Dims dims, VoxelType type, const Mat4& worldFromVoxel, void* data, std::shared_ptr<void> owner);

  // Throws InputError(context, "dims", ...) if dims*type is invalid or over the cap.
  static std::uint64_t checkedByteSize(Dims dims, VoxelType type, std::uint64_t memoryCap,
                                       const std::string& context = {});

  const Dims& dims() const { return dims_; }
  VoxelType type() const { return type_; }
  std::int64_t voxelCount() const { return dims_.count(); }
  std::size_t byteSize() const { return std::size_t(dims_.count()) * voxelSize(type_); }
  bool empty() const { return dims_.count() == 0; }

  const Mat4& worldFromVoxel() const { return worldFromVoxel_; }
  Mat4 voxelFromWorld() const;
  void setWorldFromVoxel(const Mat4& m) { worldFromVoxel_ = m; }
  Vec3 spacing() const;  // mm, column norms of worldFromVoxel
  // Three-letter orientation code (nibabel convention): the world direction each voxel axis
  // points to most, e.g. "LAS" means +i -> Left, +j -> Anterior, +k -> Superior.
  std::string orientationCode() const;
  // Axis-aligned world bounding box of the voxel centres' hull extended by half a voxel.
  Box worldBounds() const;

  // Real value = slope * stored + intercept (NIfTI scl_*, DICOM Rescale*).
  double slope() const { return slope_; }
  double intercept() const { return intercept_; }
  void setRescale(double slope, double intercept) { slope_ = slope; intercept_ = intercept; }

  void* data() { return data_.get(); }
  const void* data() const { return data_.get(); }
  template <class T> T* dataAs() { LL_CHECK_TYPE<T>(); return static_cast<T*>(data()); }
  template <class T> const T* dataAs() const { LL_CHECK_TYPE<T>(); return static_cast<const T*>(data()); }

  std::int64_t index(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return (k * dims_.y + j) * dims_.x + i;
  }
  double storedAt(std::int64_t idx) const;                 // stored value as double
  double valueAt(std::int64_t idx) const { return slope_ * storedAt(idx) + intercept_; }
  double valueAt(std::int64_t i, std::int64_t j, std::int64_t k) const { return valueAt(index(i, j, k)); }

  ValueRange storedRange() const;  // min/max of the stored values (NaNs ignored)
  ValueRange valueRange() const;   // min/max of real values
  Histogram histogram(std::size_t bins) const;                  // over valueRange()
  Histogram histogram(std::size_t bins, double lo, double hi) const;  // values outside are dropped
  std::uint64_t nanCount() const;

  VolumeView view() const;
  template <class T> VolumeViewT<T> viewAs() const { return view().as<T>(); }

  // Free-form facts: "format", "path", "modality", "description", ...
  std::map<std::string, std::string>& meta() { return meta_; }
  const std::map<std::string, std::string>& meta() const { return meta_; }

 private:
  template <class T> void LL_CHECK_TYPE() const;
  struct FreeAligned { void operator()(void* p) const noexcept; };
  // Owned (aligned_alloc) or borrowed (aliasing the owner's shared_ptr: see borrow()).
  Dims dims_{};
  VoxelType type_ = VoxelType::UInt8;
  Mat4 worldFromVoxel_ = Mat4::identity();
  double slope_ = 1.0, intercept_ = 0.0;
  std::shared_ptr<void> data_;
  std::map<std::string, std::string> meta_;
};

void throwTypeMismatch(VoxelType want, VoxelType have);

template <class T>
void Volume::LL_CHECK_TYPE() const {
  if (VoxelTypeOf<T>::value != type_) throwTypeMismatch(VoxelTypeOf<T>::value, type_);
}

// Orientation code of an arbitrary worldFromVoxel (RAS+ world).
std::string orientationCode(const Mat4& worldFromVoxel);

}  // namespace ll
