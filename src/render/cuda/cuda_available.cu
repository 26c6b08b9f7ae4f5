// Device discovery: cudaAvailable() and cudaDeviceInfo(). Never throws: callers use the answer
// to fall back to the CPU.
#include <cuda_runtime.h>

#include <string>

#include "render/cuda/cuda_renderer.hpp"

namespace ll::render {

bool cudaAvailable(std::string* why) {
  int n = 0;
  cudaError_t e = cudaGetDeviceCount(&n);
  if (e != cudaSuccess) {
    cudaGetLastError();
    if (why) *why = std::string("no CUDA device: ") + cudaGetErrorString(e);
    return false;
  }
  if (n <= 0) {
    if (why) *why = "no CUDA device: 0 devices";
    return false;
  }
  if (why) why->clear();
  return true;
}

bool cudaDeviceInfo(int device, CudaDeviceInfo& info, std::string* why) {
  if (!cudaAvailable(why)) return false;
  cudaDeviceProp p{};
  cudaError_t e = cudaGetDeviceProperties(&p, device);
  if (e != cudaSuccess) {
    cudaGetLastError();
    if (why) *why = std::string("cudaGetDeviceProperties: ") + cudaGetErrorString(e);
    return false;
  }
  info.device = device;
  info.name = p.name;
  info.computeMajor = p.major;
  info.computeMinor = p.minor;
  info.multiprocessors = p.multiProcessorCount;
  info.globalMemoryBytes = p.totalGlobalMem;
  info.l2CacheBytes = p.l2CacheSize;
  // cudaDeviceProp lost memoryClockRate in CUDA 13: ask the attributes (kHz, bits).
  int clockKHz = 0, busBits = 0;
  if (cudaDeviceGetAttribute(&clockKHz, cudaDevAttrMemoryClockRate, device) == cudaSuccess &&
      cudaDeviceGetAttribute(&busBits, cudaDevAttrGlobalMemoryBusWidth, device) == cudaSuccess)
    info.memoryBandwidthGBs = 2.0 * double(clockKHz) * 1e3 * double(busBits) / 8.0 * 1e-9;
  else
    cudaGetLastError();
  return true;
}

const char* cudaVolumeStorageName(CudaVolumeStorage s) {
  return s == CudaVolumeStorage::Texture ? "texture" : "linear";
}

}  // namespace ll::render
