// The viewer hook: frames rendered straight into an OpenGL pixel-unpack buffer registered with
// CUDA (cudaGraphicsGLRegisterBuffer), so a frame never travels device -> host -> device. The
// viewer binds the buffer as GL_PIXEL_UNPACK_BUFFER and calls glTexSubImage2D(..., nullptr):
// a copy on the GPU. Needs the GL context current on the calling thread and a CUDA device that
// drives that context (not the case for a headless GPU or a software GL: attach then fails
// with the runtime's message and the viewer keeps its host path).
#include <chrono>

#include "core/error.hpp"
#include "render/cuda/cuda_renderer_impl.cuh"

#if __has_include(<GL/gl.h>)
#include <GL/gl.h>
#include <cuda_gl_interop.h>
#define LL_HAVE_GL_INTEROP 1
#else
#define LL_HAVE_GL_INTEROP 0
#endif

namespace ll::render {

bool CudaRenderer::attachGlPixelBuffer(unsigned int glBuffer, int width, int height, std::string* why) {
#if LL_HAVE_GL_INTEROP
  Impl& im = *impl_;
  detachGlPixelBuffer();
  if (width <= 0 || height <= 0) {
    if (why) *why = "attachGlPixelBuffer: expected a positive size";
    return false;
  }
  cudaError_t e = cudaGraphicsGLRegisterBuffer(&im.glResource, GLuint(glBuffer), cudaGraphicsRegisterFlagsWriteDiscard);
  if (e != cudaSuccess) {
    cudaGetLastError();
    im.glResource = nullptr;
    if (why) *why = std::string("cudaGraphicsGLRegisterBuffer: ") + cudaGetErrorString(e);
    return false;
  }
  im.glWidth = width;
  im.glHeight = height;
  if (why) why->clear();
  return true;
#else
  (void)glBuffer;
  (void)width;
  (void)height;
  if (why) *why = "built without OpenGL headers: no CUDA-OpenGL interop";
  return false;
#endif
}

void CudaRenderer::detachGlPixelBuffer() {
  Impl& im = *impl_;
  if (im.glResource) cudaGraphicsUnregisterResource(im.glResource);
  im.glResource = nullptr;
  im.glWidth = im.glHeight = 0;
}

bool CudaRenderer::hasGlPixelBuffer() const { return impl_->glResource != nullptr; }

FrameStats CudaRenderer::renderToGlPixelBuffer(const Camera& camera, const Mat4& worldFromModel,
                                               const RenderSettings& settings) {
  auto t0 = std::chrono::steady_clock::now();
  Impl& im = *impl_;
  LL_CHECK(im.haveTf);
  if (!im.glResource) throw CudaError("renderToGlPixelBuffer: no GL buffer attached");
  if (camera.width != im.glWidth || camera.height != im.glHeight)
    throw CudaError("renderToGlPixelBuffer: the camera size differs from the attached GL buffer's");
  FrameParams f = makeFrameParams(camera, worldFromModel, im.geometry, settings, float(im.range.max - im.range.min),
                                  im.baked.source().opacityUnitVoxels);
  cuda::check(cudaGraphicsMapResources(1, &im.glResource, im.stream), "cudaGraphicsMapResources");
  void* ptr = nullptr;
  std::size_t size = 0;
  FrameStats st;
  try {
    cuda::check(cudaGraphicsResourceGetMappedPointer(&ptr, &size, im.glResource), "cudaGraphicsResourceGetMappedPointer");
    if (size < std::size_t(camera.width) * std::size_t(camera.height) * 4)
      throw CudaError("renderToGlPixelBuffer: the GL buffer is smaller than width * height * 4 bytes");
    uchar4* pbo = static_cast<uchar4*>(ptr);
    const bool direct = f.renderWidth == camera.width && f.renderHeight == camera.height;
    if (direct) {
      st = im.launch(f, pbo);
    } else {
      im.reserveImage(f.renderWidth, f.renderHeight);
      st = im.launch(f, im.image.get());
      im.upscale(im.image.get(), f.renderWidth, f.renderHeight, pbo, camera.width, camera.height);
    }
  } catch (...) {
    cudaGraphicsUnmapResources(1, &im.glResource, im.stream);
    throw;
  }
  cuda::check(cudaGraphicsUnmapResources(1, &im.glResource, im.stream), "cudaGraphicsUnmapResources");
  cuda::check(cudaStreamSynchronize(im.stream), "renderToGlPixelBuffer");
  im.timing.downloadMs = 0.0;
  im.timing.totalMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

}  // namespace ll::render
