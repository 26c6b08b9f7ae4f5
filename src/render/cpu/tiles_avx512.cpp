// Tile renderer built for the avx512 instruction set (flags set in CMakeLists.txt).
#include "render/cpu/tiles_impl.hpp"

namespace ll::render::detail {
LL_DEFINE_TILE_FN(renderTilesAvx512)
}  // namespace ll::render::detail
