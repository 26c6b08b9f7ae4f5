#include "app/viewer/screenshot.hpp"

#include <epoxy/gl.h>

#include <cstring>
#include <vector>

#include "io/png.hpp"

namespace ll::app {

Image readFramebuffer(int width, int height) {
  Image img(width, height);
  std::vector<Rgba8> rows(std::size_t(width) * height);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  // OpenGL's row 0 is the bottom; Image's row 0 is the top.
  for (int y = 0; y < height; ++y)
    std::memcpy(&img.at(0, y), &rows[std::size_t(height - 1 - y) * width], std::size_t(width) * sizeof(Rgba8));
  for (std::size_t i = 0; i < img.pixelCount(); ++i) img.data()[i].a = 255;
  return img;
}

void writeScreenshot(const std::filesystem::path& path, int width, int height) {
  io::writePng(readFramebuffer(width, height), path);
}

}  // namespace ll::app
