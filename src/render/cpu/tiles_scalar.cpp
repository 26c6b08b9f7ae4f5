// Tile renderer built for the scalar instruction set (flags set in CMakeLists.txt).
#include "render/cpu/tiles_impl.hpp"

namespace ll::render::detail {
LL_DEFINE_TILE_FN(renderTilesScalar)
}  // namespace ll::render::detail
