#pragma once
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/hd.hpp"

namespace ll {

enum class VoxelType : std::uint8_t { UInt8, Int16, UInt16, Int32, Float32 };

LL_HD_INLINE constexpr std::size_t voxelSize(VoxelType t) {
  switch (t) {
    case VoxelType::UInt8: return 1;
    case VoxelType::Int16:
    case VoxelType::UInt16: return 2;
    case VoxelType::Int32:
    case VoxelType::Float32: return 4;
  }
  return 0;
}

// Canonical lower-case names: uint8, int16, uint16, int32, float32.
std::string_view voxelTypeName(VoxelType t);
// Accepts the canonical names and common aliases (u8, uchar, short, float, ...).
std::optional<VoxelType> parseVoxelType(std::string_view name);

template <class T> struct VoxelTypeOf;
template <> struct VoxelTypeOf<std::uint8_t> { static constexpr VoxelType value = VoxelType::UInt8; };
template <> struct VoxelTypeOf<std::int16_t> { static constexpr VoxelType value = VoxelType::Int16; };
template <> struct VoxelTypeOf<std::uint16_t> { static constexpr VoxelType value = VoxelType::UInt16; };
template <> struct VoxelTypeOf<std::int32_t> { static constexpr VoxelType value = VoxelType::Int32; };
template <> struct VoxelTypeOf<float> { static constexpr VoxelType value = VoxelType::Float32; };

// Calls f(T{}) with the C++ type of t: dispatchVoxelType(t, [&](auto tag){ using T = decltype(tag); ... });
template <class F>
decltype(auto) dispatchVoxelType(VoxelType t, F&& f) {
  switch (t) {
    case VoxelType::UInt8: return f(std::uint8_t{});
    case VoxelType::Int16: return f(std::int16_t{});
    case VoxelType::UInt16: return f(std::uint16_t{});
    case VoxelType::Int32: return f(std::int32_t{});
    case VoxelType::Float32: break;
  }
  return f(float{});
}

}  // namespace ll
