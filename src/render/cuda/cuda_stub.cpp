// The CUDA backend in a build without CUDA (LAYERLENS_CUDA=OFF, or AUTO without nvcc): the same
// API, so callers need no #ifdef; cudaAvailable() says why and the constructor throws.
#include <string>

#include "render/cuda/cuda_renderer.hpp"

namespace ll::render {

namespace {
const char* kWhy = "built without CUDA (configure with -DLAYERLENS_CUDA=ON and nvcc on PATH)";
}

bool cudaAvailable(std::string* why) {
  if (why) *why = kWhy;
  return false;
}

bool cudaDeviceInfo(int, CudaDeviceInfo&, std::string* why) { return cudaAvailable(why); }

const char* cudaVolumeStorageName(CudaVolumeStorage s) {
  return s == CudaVolumeStorage::Texture ? "texture" : "linear";
}

struct CudaRenderer::Impl {};

CudaRenderer::CudaRenderer(std::shared_ptr<const Volume>, const CudaRendererOptions&) { throw CudaError(kWhy); }
CudaRenderer::~CudaRenderer() = default;
// Unreachable: no object can be constructed. Defined so that the library links.
void CudaRenderer::setTransferFunction(const TransferFunction&) { throw CudaError(kWhy); }
const TransferFunction& CudaRenderer::transferFunction() const { throw CudaError(kWhy); }
const BakedTf& CudaRenderer::bakedTf() const { throw CudaError(kWhy); }
void CudaRenderer::setLenses(const LensSet&) { throw CudaError(kWhy); }
const LensSet& CudaRenderer::lenses() const { throw CudaError(kWhy); }
void CudaRenderer::setLabelBands(const LabelBandsView&) { throw CudaError(kWhy); }
const LabelBandsView& CudaRenderer::labelBands() const { throw CudaError(kWhy); }
FrameStats CudaRenderer::render(const Camera&, const Mat4&, const RenderSettings&, Image&, const RenderControl&) {
  throw CudaError(kWhy);
}
bool CudaRenderer::attachGlPixelBuffer(unsigned int, int, int, std::string* why) { return cudaAvailable(why); }
void CudaRenderer::detachGlPixelBuffer() {}
bool CudaRenderer::hasGlPixelBuffer() const { return false; }
FrameStats CudaRenderer::renderToGlPixelBuffer(const Camera&, const Mat4&, const RenderSettings&) { throw CudaError(kWhy); }
const Volume& CudaRenderer::volume() const { throw CudaError(kWhy); }
const VolumeGeometry& CudaRenderer::geometry() const { throw CudaError(kWhy); }
ValueRange CudaRenderer::valueRange() const { throw CudaError(kWhy); }
const CudaRendererOptions& CudaRenderer::options() const { throw CudaError(kWhy); }
const CudaDeviceInfo& CudaRenderer::deviceInfo() const { throw CudaError(kWhy); }
const CudaFrameTiming& CudaRenderer::lastTiming() const { throw CudaError(kWhy); }
double CudaRenderer::uploadMs() const { return 0.0; }
double CudaRenderer::gradientBuildMs() const { return 0.0; }
double CudaRenderer::visibleBrickShare() const { return 0.0; }
std::size_t CudaRenderer::deviceBytes() const { return 0; }
std::string CudaRenderer::isaName() const { throw CudaError(kWhy); }
std::string CudaRenderer::description() const { throw CudaError(kWhy); }

}  // namespace ll::render
