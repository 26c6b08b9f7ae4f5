#pragma once
// The renderer's image on a textured quad (OpenGL 3.3 core). Coarse passes are smaller images;
// the texture is stretched over the same rectangle with linear filtering.
#include <epoxy/gl.h>

#include "core/image.hpp"

namespace ll::app {

class GlImageQuad {
 public:
  GlImageQuad();  // needs a current GL 3.3 context
  ~GlImageQuad();
  GlImageQuad(const GlImageQuad&) = delete;
  GlImageQuad& operator=(const GlImageQuad&) = delete;

  void upload(const Image& image);
  bool hasImage() const { return w_ > 0; }
  // Draws over the framebuffer rectangle (x, y from the bottom-left, in pixels), opaque (no
  // blending), inside the current scissor box when the scissor test is on.
  void draw(int x, int y, int width, int height) const;

 private:
  GLuint tex_ = 0, vao_ = 0, program_ = 0;
  int w_ = 0, h_ = 0;
};

}  // namespace ll::app
