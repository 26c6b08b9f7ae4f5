#pragma once
// Window content -> PNG: glReadPixels of the back buffer (after everything, the lens outline and
// the panels included, is drawn and before the swap), rows flipped to top-first, written
// atomically by ll::io::writePng.
#include <filesystem>

#include "core/image.hpp"

namespace ll::app {

Image readFramebuffer(int width, int height);
void writeScreenshot(const std::filesystem::path& path, int width, int height);

}  // namespace ll::app
