#pragma once
// The read options live in ll::scene (scene/read_options_cli.hpp), shared with the viewer.
#include "scene/read_options_cli.hpp"

namespace ll::cli {
using scene::addReadOptions;
using scene::ReadCliOptions;
using scene::toReadOptions;
}  // namespace ll::cli
