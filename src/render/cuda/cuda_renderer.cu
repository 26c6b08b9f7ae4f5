// CudaRenderer: upload, tables, and the launch of the one kernel (see cuda_kernels.cuh).
#include <algorithm>
#include <chrono>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "core/error.hpp"
#include "render/common/brick_grid.hpp"
#include "render/common/upscale.hpp"
#include "render/cuda/cuda_kernels.cuh"
#include "render/cuda/cuda_memory.hpp"
#include "render/cuda/cuda_renderer_impl.cuh"

namespace ll::render {

using cuda::check;

namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

int blocksFor(std::int64_t n, int threads) { return int((n + threads - 1) / threads); }

template <class T>
constexpr bool kLabelTypes = std::is_same_v<T, std::uint8_t> || std::is_same_v<T, std::int16_t> ||
                             std::is_same_v<T, std::uint16_t>;

// Normalized-float texture reads return stored / max(T) (signed: / 32767).
template <class T>
constexpr float textureToStored() {
  if constexpr (std::is_same_v<T, std::uint8_t>) return 255.f;
  else if constexpr (std::is_same_v<T, std::int16_t>) return 32767.f;
  else if constexpr (std::is_same_v<T, std::uint16_t>) return 65535.f;
  else return 1.f;
}

// dispatchVoxelType over the types the device holds (int32 volumes are uploaded as float32: exact
// up to 2^24, and one kernel family fewer to compile).
template <class F>
void dispatchDeviceType(VoxelType t, F&& f) {
  switch (t) {
    case VoxelType::UInt8: f(std::uint8_t{}); return;
    case VoxelType::Int16: f(std::int16_t{}); return;
    case VoxelType::UInt16: f(std::uint16_t{}); return;
    case VoxelType::Int32:
    case VoxelType::Float32: break;
  }
  f(float{});
}

}  // namespace

void cuda::DeviceTable::upload(const TfTableView& v, const OpacityRangeView& r, cudaStream_t s) {
  entries.upload(v.entries, std::size_t(v.size), s);
  prefix.upload(r.prefix, std::size_t(v.size) + 1, s);
  view = v;
  view.entries = entries.get();
  view.bandEntries = nullptr;  // the lens bakes its own tables; nothing on the device reads these
  view.bandCount = 0;
  view.preint = nullptr;
  view.preintSize = 0;
  view.bandPreint = nullptr;
  range = r;
  range.prefix = prefix.get();
}

void cuda::DeviceLensTable::upload(const ClassTable& host, std::size_t brickCount, cudaStream_t s) {
  table.upload(host.table, host.range, s);
  view = ClassTable{table.view, table.range, nullptr};
  if (host.bricks) {
    bricks.upload(host.bricks, brickCount, s);
    view.bricks = bricks.get();
  }
}

// ---------------------------------------------------------------------------------------------
CudaRenderer::Impl::Impl(std::shared_ptr<const Volume> v, const CudaRendererOptions& o)
    : volume(std::move(v)), options(o) {
  LL_CHECK(volume != nullptr);
  LL_CHECK(!volume->empty());
  std::string why;
  if (!cudaAvailable(&why)) throw CudaError(why);
  if (!cudaDeviceInfo(options.device, device, &why)) throw CudaError(why);
  check(cudaSetDevice(options.device), "cudaSetDevice");
  // Everything below is counted before the first allocation and refused over min(cap, free).
  std::size_t freeBytes = 0, totalBytes = 0;
  check(cudaMemGetInfo(&freeBytes, &totalBytes), "cudaMemGetInfo");
  context = volume->meta().count("path") ? volume->meta().at("path") : std::string();
  deviceLabel = "CUDA device " + std::to_string(options.device) + " (" + device.name + ")";
  options.gradients =
      planCudaMemory(volume->dims(), volume->type(), options, freeBytes, deviceLabel, context).gradients;
  const int threads = options.blockW * options.blockH;
  if (options.blockW < 1 || options.blockH < 1 || threads % 32 != 0 || threads > 256) {
    options.blockW = 16;  // the warp reduction needs whole warps; 256 is the launch bound
    options.blockH = 8;
  }
  if (options.brickSize < 2) options.brickSize = 2;
  check(cudaStreamCreateWithFlags(&stream, cudaStreamNonBlocking), "cudaStreamCreate");
  check(cudaEventCreate(&evStart), "cudaEventCreate");
  check(cudaEventCreate(&evStop), "cudaEventCreate");
  const Dims& d = volume->dims();
  geometry.worldFromVoxel = volume->worldFromVoxel();
  geometry.nx = int(d.x);
  geometry.ny = int(d.y);
  geometry.nz = int(d.z);
  range = volume->valueRange();
  Mat4 inv;
  if (!invert(geometry.worldFromVoxel, inv)) inv = Mat4::identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) modelGradFromVoxelGrad.m[i][j] = float(inv.m[j][i]);
  auto t0 = std::chrono::steady_clock::now();
  uploadVolume();
  buildBricks();
  counters.resize(1);
  check(cudaStreamSynchronize(stream), "upload");
  uploadMs = msSince(t0);
}

CudaRenderer::Impl::~Impl() {
  // Destructors must not throw: errors here are ignored (the context may already be gone).
  if (glResource) cudaGraphicsUnregisterResource(glResource);
  if (volumeTex) cudaDestroyTextureObject(volumeTex);
  if (volumeArray) cudaFreeArray(volumeArray);
  if (gradientTex) cudaDestroyTextureObject(gradientTex);
  if (gradientArray) cudaFreeArray(gradientArray);
  if (evStart) cudaEventDestroy(evStart);
  if (evStop) cudaEventDestroy(evStop);
  if (stream) cudaStreamDestroy(stream);
}

namespace {

// A 3D texture over a device or host array of T (channel: T itself, or float for int32).
cudaTextureObject_t makeTexture(cudaArray_t& array, const cudaChannelFormatDesc& desc, const void* src,
                                std::size_t rowBytes, int nx, int ny, int nz, cudaMemcpyKind kind,
                                cudaTextureReadMode readMode) {
  cudaExtent ext = make_cudaExtent(std::size_t(nx), std::size_t(ny), std::size_t(nz));
  check(cudaMalloc3DArray(&array, &desc, ext), "cudaMalloc3DArray");
  cudaMemcpy3DParms p{};
  p.srcPtr = make_cudaPitchedPtr(const_cast<void*>(src), rowBytes, std::size_t(nx), std::size_t(ny));
  p.dstArray = array;
  p.extent = ext;
  p.kind = kind;
  check(cudaMemcpy3D(&p), "cudaMemcpy3D");
  cudaResourceDesc rd{};
  rd.resType = cudaResourceTypeArray;
  rd.res.array.array = array;
  cudaTextureDesc td{};
  td.addressMode[0] = td.addressMode[1] = td.addressMode[2] = cudaAddressModeClamp;
  td.filterMode = cudaFilterModeLinear;
  td.readMode = readMode;
  td.normalizedCoords = 0;
  cudaTextureObject_t tex = 0;
  check(cudaCreateTextureObject(&tex, &rd, &td, nullptr), "cudaCreateTextureObject");
  return tex;
}

}  // namespace

void CudaRenderer::Impl::uploadVolume() {
  const int nx = geometry.nx, ny = geometry.ny, nz = geometry.nz;
  std::vector<float> asFloat;
  const void* src = volume->data();
  deviceType = volume->type();
  if (deviceType == VoxelType::Int32) {
    asFloat.resize(std::size_t(volume->voxelCount()));
    const auto* v = static_cast<const std::int32_t*>(volume->data());
    for (std::size_t i = 0; i < asFloat.size(); ++i) asFloat[i] = float(v[i]);
    src = asFloat.data();
    deviceType = VoxelType::Float32;
  }
  const std::size_t bytes = std::size_t(volume->voxelCount()) * voxelSize(deviceType);
  voxels.upload(static_cast<const unsigned char*>(src), bytes, stream);
  check(cudaStreamSynchronize(stream), "volume upload");  // asFloat dies at the end of this scope
  if (options.storage != CudaVolumeStorage::Texture) return;
  dispatchDeviceType(deviceType, [&](auto tag) {
    using T = decltype(tag);
    // Hardware filtering of 8/16-bit integers returns normalized floats; floats as they are.
    const cudaTextureReadMode mode = std::is_same_v<T, float> ? cudaReadModeElementType : cudaReadModeNormalizedFloat;
    volumeTex = makeTexture(volumeArray, cudaCreateChannelDesc<T>(), voxels.get(), std::size_t(nx) * sizeof(T), nx, ny,
                            nz, cudaMemcpyDeviceToDevice, mode);
    texToStored = textureToStored<T>();
  });
}

void CudaRenderer::Impl::buildBricks() {
  // The ranges come from the host (render/common/brick_grid.hpp, the CPU backend's build: one
  // copy of the grid for every backend, ~0.1 s for 640^3 on two cores, less beside a GPU) while
  // the volume is uploaded; the host copy also feeds LensTables (per-lens brick flags are
  // classified on the host, as the CPU's).
  BrickGrid g = buildBrickGrid(*volume, options.brickSize, 0);
  bx = g.bricks.bx;
  by = g.bricks.by;
  bz = g.bricks.bz;
  brickRangesHost = std::move(g.bricks.ranges);
  brickRanges.upload(brickRangesHost.data(), brickRangesHost.size(), stream);
  brickVisible.resize(brickRangesHost.size());
}

void CudaRenderer::Impl::classifyBricks() {
  TfTableView v = baked.view();
  std::vector<std::int32_t> prefix = opacityPrefix(v.entries, v.size);
  bakedPrefix.upload(prefix.data(), prefix.size(), stream);
  OpacityRangeView r{bakedPrefix.get(), v.size, v.lo, v.hi};
  const int n = int(brickRanges.size());
  cuda::classifyBricksKernel<<<blocksFor(n, 128), 128, 0, stream>>>(brickRanges.get(), n, r, brickVisible.get());
  check(cudaGetLastError(), "classifyBricksKernel");
  brickVisibleHost.resize(std::size_t(n));
  check(cudaMemcpyAsync(brickVisibleHost.data(), brickVisible.get(), std::size_t(n), cudaMemcpyDeviceToHost, stream),
        "cudaMemcpy (brick flags)");
  check(cudaStreamSynchronize(stream), "classifyBricks");
}

void CudaRenderer::Impl::buildGradients() {
  auto t0 = std::chrono::steady_clock::now();
  const int nx = geometry.nx, ny = geometry.ny, nz = geometry.nz;
  Mat4 inv;
  if (!invert(geometry.worldFromVoxel, inv)) inv = Mat4::identity();
  cuda::Mat3d G;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) G.m[i][j] = inv.m[j][i];
  const double slope = volume->slope();
  gradients.resize(std::size_t(volume->voxelCount()) * 4);
  cuda::DeviceArray<unsigned long long> maxBits(1);
  check(cudaMemsetAsync(maxBits.get(), 0, sizeof(unsigned long long), stream), "cudaMemset");
  const int grid = std::min(blocksFor(volume->voxelCount(), 256), 4 * 1024);
  dispatchDeviceType(deviceType, [&](auto tag) {
    using T = decltype(tag);
    const T* d = reinterpret_cast<const T*>(voxels.get());
    cuda::gradientMaxKernel<T><<<grid, 256, 0, stream>>>(d, nx, ny, nz, G, slope, maxBits.get());
    check(cudaGetLastError(), "gradientMaxKernel");
    unsigned long long bits = 0;
    check(cudaMemcpyAsync(&bits, maxBits.get(), sizeof bits, cudaMemcpyDeviceToHost, stream), "cudaMemcpy");
    check(cudaStreamSynchronize(stream), "gradientMaxKernel");
    double m;
    std::memcpy(&m, &bits, sizeof m);
    if (!(m > 0.0)) m = 1.0;
    gradientScale = float(m / 32767.0);
    cuda::gradientQuantizeKernel<T><<<grid, 256, 0, stream>>>(d, nx, ny, nz, G, slope, 32767.0 / m, gradients.get());
    check(cudaGetLastError(), "gradientQuantizeKernel");
  });
  if (options.storage == CudaVolumeStorage::Texture) {
    check(cudaStreamSynchronize(stream), "gradients");
    gradientTex = makeTexture(gradientArray, cudaCreateChannelDesc<short4>(), gradients.get(),
                              std::size_t(nx) * 4 * sizeof(std::int16_t), nx, ny, nz, cudaMemcpyDeviceToDevice,
                              cudaReadModeNormalizedFloat);
  }
  check(cudaStreamSynchronize(stream), "gradients");
  gradientMs = msSince(t0);
}

void CudaRenderer::Impl::invalidateLenses() {
  lensTables.invalidate();
  for (auto& d : lensDevice) d.exponent = -1.f;
  fadedDevice.exponent = -1.f;
}

const cuda::TableSet& CudaRenderer::Impl::tablesFor(float exponent) {
  for (const auto& t : tableCache)
    if (t->exponent == exponent) return *t;
  if (tableCache.size() >= 4) tableCache.erase(tableCache.begin());
  auto t = std::make_unique<cuda::TableSet>();
  t->exponent = exponent;
  t->host = StepTables(baked.view(), exponent);
  t->device.upload(t->host, stream);
  check(cudaStreamSynchronize(stream), "table upload");
  tableCache.push_back(std::move(t));
  return *tableCache.back();
}

LensClassifier CudaRenderer::Impl::lensClassifier(const cuda::TableSet& ts, const Camera& camera) {
  const float e = ts.exponent;
  lensTables.prepare(lenses, baked, e, ts.host, brickVisibleHost, brickRangesHost);
  const LensClassifier h = lensTables.classifier(lenses, ts.host, brickVisibleHost, camera);
  LensClassifier d = h;
  const std::size_t nb = brickRangesHost.size();
  if (lenses.contextFade != 1.f) {
    cuda::DeviceLensTable& f = fadedDevice;
    if (f.exponent != e || f.fade != lenses.contextFade) {
      f.upload(h.context, nb, stream);
      f.exponent = e;
      f.fade = lenses.contextFade;
    }
    d.context = f.view;
  } else {
    d.context = ClassTable{ts.device.view, ts.device.range, brickVisible.get()};
  }
  for (int l = 0; l < h.lenses.count; ++l) {
    const Lens& L = h.lenses.lenses[l];
    cuda::DeviceLensTable& t = lensDevice[l];
    if (t.exponent != e || t.band != L.band || t.mode != L.mode || t.boost != L.boost || t.xray != L.xray) {
      t.upload(h.inside[l], nb, stream);
      t.exponent = e;
      t.band = L.band;
      t.mode = L.mode;
      t.boost = L.boost;
      t.xray = L.xray;
    }
    d.inside[l] = t.view;
  }
  check(cudaStreamSynchronize(stream), "lens table upload");
  return d;
}

// ---------------------------------------------------------------------------------------------
namespace {

struct LaunchCtx {
  CudaRenderer::Impl& im;
  const FrameParams& f;
  SkipGridView grid;
  uchar4* target;
  cuda::Counters* counters;
  const LensClassifier* lens;  // null: the plain TF classifier
};

template <class Sampler, class Classifier>
void launchKernel(const LaunchCtx& c, const Sampler& s, const Classifier& k) {
  const auto& o = c.im.options;
  dim3 block(unsigned(o.blockW), unsigned(o.blockH));
  dim3 grid(unsigned((c.f.renderWidth + o.blockW - 1) / o.blockW), unsigned((c.f.renderHeight + o.blockH - 1) / o.blockH));
  check(cudaEventRecord(c.im.evStart, c.im.stream), "cudaEventRecord");
  cuda::rayCastKernel<Sampler, Classifier><<<grid, block, 0, c.im.stream>>>(c.f, s, k, c.grid, c.target, c.counters);
  check(cudaGetLastError(), "rayCastKernel launch");
  check(cudaEventRecord(c.im.evStop, c.im.stream), "cudaEventRecord");
}

// Classifier choice: the plain TF, or the lens classifier (built by lensClassifier()).
template <class Sampler>
void launchWithClassifier(const LaunchCtx& c, const cuda::TableSet& ts, const Sampler& s) {
  if (c.lens == nullptr) {
    TfClassifier k{ts.device.view, ts.device.range, c.im.brickVisible.get()};
    launchKernel(c, s, k);
  } else {
    launchKernel(c, s, *c.lens);
  }
}

template <class T>
void launchTyped(const LaunchCtx& c, const cuda::TableSet& ts, bool precomputed) {
  auto& im = c.im;
  const VolumeView vv = im.volume->view();
  GridShape shape{im.geometry.nx, im.geometry.ny, im.geometry.nz};
  const T* data = reinterpret_cast<const T*>(im.voxels.get());
  if (im.options.storage == CudaVolumeStorage::Texture && im.volumeTex) {
    if (precomputed && im.gradientTex) {
      cuda::TextureSampler<true> s{im.volumeTex, im.texToStored, vv.slope, vv.intercept, im.modelGradFromVoxelGrad,
                                   im.gradientTex, 32767.f * im.gradientScale};
      launchWithClassifier(c, ts, s);
    } else {
      cuda::TextureSampler<false> s{im.volumeTex, im.texToStored, vv.slope, vv.intercept, im.modelGradFromVoxelGrad, 0,
                                    1.f};
      launchWithClassifier(c, ts, s);
    }
    return;
  }
  if constexpr (kLabelTypes<T>) {
    if (im.labelBands.count > 0) {
      if (precomputed) {
        LabeledSampler<T, PrecomputedGradientSampler<T>> s{
            {data, shape, vv.slope, vv.intercept, GradientGridView{im.gradients.get(), im.gradientScale}}, im.labelBands};
        launchWithClassifier(c, ts, s);
      } else {
        LabeledSampler<T, TrilinearSampler<T>> s{{data, shape, vv.slope, vv.intercept, im.modelGradFromVoxelGrad},
                                                 im.labelBands};
        launchWithClassifier(c, ts, s);
      }
      return;
    }
  }
  if (precomputed) {
    PrecomputedGradientSampler<T> s{data, shape, vv.slope, vv.intercept,
                                    GradientGridView{im.gradients.get(), im.gradientScale}};
    launchWithClassifier(c, ts, s);
  } else {
    TrilinearSampler<T> s{data, shape, vv.slope, vv.intercept, im.modelGradFromVoxelGrad};
    launchWithClassifier(c, ts, s);
  }
}

}  // namespace

FrameStats CudaRenderer::Impl::launch(const FrameParams& frame, uchar4* target) {
  auto t0 = std::chrono::steady_clock::now();
  const cuda::TableSet& ts = tablesFor(frame.opacityExponent);
  LensClassifier lens;
  const bool useLens = !lenses.empty();
  if (useLens) lens = lensClassifier(ts, frame.camera);
  timing.tablesMs = msSince(t0);
  const bool precomputed = options.gradients == GradientMode::Precomputed && frame.shading;
  if (precomputed && gradients.empty()) buildGradients();
  cuda::Counters* ctr = options.countSamples ? counters.get() : nullptr;
  if (ctr) check(cudaMemsetAsync(ctr, 0, sizeof(cuda::Counters), stream), "cudaMemset (counters)");
  LaunchCtx c{*this, frame,
              SkipGridView{brickRanges.get(), brickVisible.get(), bx, by, bz, options.brickSize,
                           1.f / float(options.brickSize)},
              target, ctr, useLens ? &lens : nullptr};
  dispatchDeviceType(deviceType, [&](auto tag) { launchTyped<decltype(tag)>(c, ts, precomputed); });
  check(cudaEventSynchronize(evStop), "rayCastKernel");
  float ms = 0.f;
  check(cudaEventElapsedTime(&ms, evStart, evStop), "cudaEventElapsedTime");
  timing.kernelMs = double(ms);
  FrameStats st;
  st.rays = std::uint64_t(frame.renderWidth) * std::uint64_t(frame.renderHeight);
  if (ctr) {
    cuda::Counters h{};
    check(cudaMemcpyAsync(&h, ctr, sizeof h, cudaMemcpyDeviceToHost, stream), "cudaMemcpy (counters)");
    check(cudaStreamSynchronize(stream), "counters");
    st.samples = h.samples;
    st.skipped = h.skipped;
    st.shaded = h.shaded;
  }
  st.ms = timing.kernelMs;
  st.width = frame.renderWidth;
  st.height = frame.renderHeight;
  return st;
}

void CudaRenderer::Impl::reserveImage(int width, int height) {
  const std::uint64_t want = cudaImageBytes(width, height), have = image.bytes();
  if (want > have) {
    std::size_t freeBytes = 0, totalBytes = 0;
    check(cudaMemGetInfo(&freeBytes, &totalBytes), "cudaMemGetInfo");
    checkCudaImage(heldBytes(), have, want, options.memoryCap, freeBytes, deviceLabel, context);
  }
  image.resize(std::size_t(width) * std::size_t(height));
}

std::size_t CudaRenderer::Impl::heldBytes() const {
  std::size_t b = voxels.bytes() + gradients.bytes() + brickRanges.bytes() + brickVisible.bytes() + image.bytes() +
                  bakedPrefix.bytes();
  if (volumeArray) b += voxels.bytes();
  if (gradientArray) b += gradients.bytes();
  for (const auto& t : tableCache) b += t->device.entries.bytes() + t->device.prefix.bytes();
  auto lens = [](const cuda::DeviceLensTable& d) {
    return d.table.entries.bytes() + d.table.prefix.bytes() + d.bricks.bytes();
  };
  for (const auto& d : lensDevice) b += lens(d);
  return b + lens(fadedDevice);
}

void CudaRenderer::Impl::upscale(const uchar4* src, int w, int h, uchar4* dst, int W, int H) {
  dim3 block(16, 16), grid(unsigned((W + 15) / 16), unsigned((H + 15) / 16));
  cuda::upscaleKernel<<<grid, block, 0, stream>>>(src, w, h, dst, W, H);
  check(cudaGetLastError(), "upscaleKernel");
}

// ---------------------------------------------------------------------------------------------
CudaRenderer::CudaRenderer(std::shared_ptr<const Volume> volume, const CudaRendererOptions& options)
    : impl_(std::make_unique<Impl>(std::move(volume), options)) {}

CudaRenderer::~CudaRenderer() = default;

void CudaRenderer::setTransferFunction(const TransferFunction& tf) {
  Impl& im = *impl_;
  im.baked = BakedTf(resolveUnits(tf, *im.volume), float(im.range.min), float(im.range.max));
  im.haveTf = true;
  im.tableCache.clear();
  im.classifyBricks();
  im.invalidateLenses();
}

const TransferFunction& CudaRenderer::transferFunction() const { return impl_->baked.source(); }
const BakedTf& CudaRenderer::bakedTf() const { return impl_->baked; }

void CudaRenderer::setLenses(const LensSet& lenses) {
  impl_->lenses = lenses;
  if (impl_->lenses.count > kMaxLenses) impl_->lenses.count = kMaxLenses;
}
const LensSet& CudaRenderer::lenses() const { return impl_->lenses; }
void CudaRenderer::setLabelBands(const LabelBandsView& bands) { impl_->labelBands = bands; }
const LabelBandsView& CudaRenderer::labelBands() const { return impl_->labelBands; }

FrameStats CudaRenderer::render(const Camera& camera, const Mat4& worldFromModel, const RenderSettings& settings,
                                Image& out, const RenderControl& control) {
  auto t0 = std::chrono::steady_clock::now();
  Impl& im = *impl_;
  LL_CHECK(im.haveTf);
  LL_CHECK(camera.width > 0 && camera.height > 0);
  if (out.width() != camera.width || out.height() != camera.height) out = Image(camera.width, camera.height);
  FrameParams f = makeFrameParams(camera, worldFromModel, im.geometry, settings, float(im.range.max - im.range.min),
                                  im.baked.source().opacityUnitVoxels);
  if (control.cancel && control.cancel->load(std::memory_order_relaxed)) {
    FrameStats s;
    s.cancelled = true;
    return s;
  }
  const int rw = f.renderWidth, rh = f.renderHeight;
  im.reserveImage(rw, rh);
  FrameStats st = im.launch(f, im.image.get());
  auto t1 = std::chrono::steady_clock::now();
  const std::size_t bytes = std::size_t(rw) * std::size_t(rh) * sizeof(uchar4);
  static_assert(sizeof(Rgba8) == sizeof(uchar4), "Rgba8 must match uchar4");
  if (rw == camera.width && rh == camera.height) {
    check(cudaMemcpyAsync(out.data(), im.image.get(), bytes, cudaMemcpyDeviceToHost, im.stream), "cudaMemcpy (image)");
    check(cudaStreamSynchronize(im.stream), "image download");
  } else {
    im.lowRes.resize(std::size_t(rw) * std::size_t(rh));
    check(cudaMemcpyAsync(im.lowRes.data(), im.image.get(), bytes, cudaMemcpyDeviceToHost, im.stream),
          "cudaMemcpy (image)");
    check(cudaStreamSynchronize(im.stream), "image download");
    upscaleBilinear(im.lowRes.data(), rw, rh, out);
  }
  im.timing.downloadMs = msSince(t1);
  im.timing.totalMs = msSince(t0);
  return st;
}

const Volume& CudaRenderer::volume() const { return *impl_->volume; }
const VolumeGeometry& CudaRenderer::geometry() const { return impl_->geometry; }
ValueRange CudaRenderer::valueRange() const { return impl_->range; }
const CudaRendererOptions& CudaRenderer::options() const { return impl_->options; }
const CudaDeviceInfo& CudaRenderer::deviceInfo() const { return impl_->device; }
const CudaFrameTiming& CudaRenderer::lastTiming() const { return impl_->timing; }
double CudaRenderer::uploadMs() const { return impl_->uploadMs; }
std::string CudaRenderer::isaName() const {
  return "sm_" + std::to_string(impl_->device.computeMajor) + std::to_string(impl_->device.computeMinor);
}
std::string CudaRenderer::description() const { return "cuda " + impl_->device.name; }
double CudaRenderer::gradientBuildMs() const { return impl_->gradientMs; }

double CudaRenderer::visibleBrickShare() const {
  const auto& v = impl_->brickVisibleHost;
  if (v.empty()) return 0.0;
  std::size_t n = 0;
  for (auto b : v) n += b;
  return double(n) / double(v.size());
}

std::size_t CudaRenderer::deviceBytes() const { return impl_->heldBytes(); }

}  // namespace ll::render
