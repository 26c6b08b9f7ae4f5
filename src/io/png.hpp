#pragma once
// PNG read/write through libpng. Writes are atomic.
#include <filesystem>

#include "core/image.hpp"

namespace ll::io {

void writePng(const Image& image, const std::filesystem::path& path);
Image readPng(const std::filesystem::path& path);

}  // namespace ll::io
