#pragma once
// The scalar lane of the kernel's lane templates (lanes.hpp, frame.hpp's ray set-up): what the
// scalar march and the CUDA kernel instantiate. The CPU's ray packets instantiate the same
// templates on VecLane (render/cpu/packet_march.hpp), which has the same members.
#include <cmath>
#include <cstdint>

#include "core/hd.hpp"
#include "render/kernel/kmath.hpp"

namespace ll::render {

// The scalar lane: what the scalar march and the CUDA kernel instantiate.
struct ScalarLane {
  using F = float;
  using I = int;
  using U = std::uint32_t;
  using M = bool;  // a lane mask: what a comparison of F gives
  LL_HD_INLINE static F splat(float v) { return v; }
  LL_HD_INLINE static I splati(int v) { return v; }
  LL_HD_INLINE static F toF(I v) { return float(v); }
  LL_HD_INLINE static I toI(F v) { return int(v); }
  LL_HD_INLINE static U toU(I v) { return U(v); }    // the same bits
  LL_HD_INLINE static I fromU(U v) { return I(v); }
  LL_HD_INLINE static F sqrt(F v) { return sqrtf(v); }
  LL_HD_INLINE static F abs(F v) { return fabsf(v); }
  LL_HD_INLINE static F pow(F x, float p) { return kpow(x, p); }
  LL_HD_INLINE static bool all(bool m) { return m; }
  LL_HD_INLINE static bool any(bool m) { return m; }
};

}  // namespace ll::render
