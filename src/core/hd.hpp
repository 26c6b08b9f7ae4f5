#pragma once
// Host-device annotation for code shared by the CPU and CUDA backends.
#if defined(__CUDACC__)
#define LL_HD __host__ __device__
#define LL_HD_INLINE __host__ __device__ __forceinline__
#else
#define LL_HD
#define LL_HD_INLINE inline
#endif
