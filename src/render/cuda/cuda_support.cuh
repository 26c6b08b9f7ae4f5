#pragma once
// Small CUDA runtime helpers for the backend (device code only: included by .cu files).
#include <cuda_runtime.h>

#include <cstddef>
#include <string>
#include <utility>

#include "render/cuda/cuda_renderer.hpp"

namespace ll::render::cuda {

// Throws CudaError naming the call and the runtime's message.
inline void check(cudaError_t e, const char* what) {
  if (e != cudaSuccess) {
    cudaGetLastError();  // clear a sticky-free error so the next call is not blamed for it
    throw CudaError(std::string("CUDA: ") + what + ": " + cudaGetErrorString(e));
  }
}

// Owning device buffer of n T (no construction: plain data only).
template <class T>
class DeviceArray {
 public:
  DeviceArray() = default;
  explicit DeviceArray(std::size_t n) { resize(n); }
  ~DeviceArray() { release(); }
  DeviceArray(const DeviceArray&) = delete;
  DeviceArray& operator=(const DeviceArray&) = delete;
  DeviceArray(DeviceArray&& o) noexcept
      : p_(std::exchange(o.p_, nullptr)), n_(std::exchange(o.n_, 0)), cap_(std::exchange(o.cap_, 0)) {}
  DeviceArray& operator=(DeviceArray&& o) noexcept {
    if (this != &o) {
      release();
      p_ = std::exchange(o.p_, nullptr);
      n_ = std::exchange(o.n_, 0);
      cap_ = std::exchange(o.cap_, 0);
    }
    return *this;
  }
  // Reallocates only when growing: frames of changing size reuse the buffer.
  void resize(std::size_t n) {
    if (n <= cap_) {
      n_ = n;
      return;
    }
    release();
    if (n == 0) return;
    check(cudaMalloc(reinterpret_cast<void**>(&p_), n * sizeof(T)), "cudaMalloc");
    n_ = cap_ = n;
  }
  void upload(const T* src, std::size_t n, cudaStream_t s = nullptr) {
    resize(n);
    if (n) check(cudaMemcpyAsync(p_, src, n * sizeof(T), cudaMemcpyHostToDevice, s), "cudaMemcpy (upload)");
  }
  void release() {
    if (p_) cudaFree(p_);
    p_ = nullptr;
    n_ = cap_ = 0;
  }
  T* get() const { return p_; }
  std::size_t size() const { return n_; }
  std::size_t bytes() const { return cap_ * sizeof(T); }
  bool empty() const { return n_ == 0; }

 private:
  T* p_ = nullptr;
  std::size_t n_ = 0, cap_ = 0;
};

}  // namespace ll::render::cuda
