#pragma once
// Voxel types as files store them (a superset of ll::VoxelType), and the conversion of a file's
// buffer into a Volume. Internal to ll::io.
#include <cstdint>
#include <cstddef>
#include <string>

#include "core/volume.hpp"

namespace ll::io::detail {

enum class FileType { UInt8, Int8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64 };

std::size_t fileTypeSize(FileType t);
std::string fileTypeName(FileType t);
// The file types a Volume holds unchanged.
bool isNative(FileType t, VoxelType* out = nullptr);

// The Volume type a non-native buffer is converted to: int8 -> int16; uint32/int64/uint64 ->
// int32 when every value fits, else float32; float64 -> float32. Needs the values for the
// range-dependent cases.
VoxelType chooseVolumeType(FileType t, const void* data, std::size_t count);

// Copies count values of type `from` at src into dst (of type `to`), converting. swapBytes
// swaps each source value's bytes first (big-endian files on this little-endian host).
void convertBuffer(const void* src, FileType from, void* dst, VoxelType to, std::size_t count, bool swapBytes);

// Swaps the bytes of each of `count` values of `size` bytes in place.
void swapInPlace(void* data, std::size_t size, std::size_t count);

// When slope == 1 and the intercept is an integer, adds the intercept into integer voxels
// (widening to int16/int32 when needed) so that stored values are the real values and the
// data stays integer; otherwise leaves the rescale on the Volume. Records what it did in meta.
void bakeIntegerRescale(Volume& v);

// Volume::checkedByteSize with an "expected ..." message: dims >= 1, no 64-bit overflow, under
// the memory cap. Called before anything allocates.
void checkVolumeSize(Dims dims, VoxelType type, std::uint64_t memoryCap, const std::string& file);

// Rejects a frame outside 0..frames-1 of a file holding `frames` 3-D volumes (InputError on
// "--frame" naming the count and the valid range).
void checkFrame(std::int64_t frame, std::int64_t frames, const std::string& file);

// Rejects spacing that is zero, negative, NaN or infinite (InputError naming file and field).
void checkSpacing(const Vec3& spacing, const std::string& file, const std::string& field);
// Rejects a worldFromVoxel with NaN/inf entries or a singular 3x3 part.
void checkAffine(const Mat4& worldFromVoxel, const std::string& file, const std::string& field);

}  // namespace ll::io::detail
