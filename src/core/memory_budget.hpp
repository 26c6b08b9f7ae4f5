#pragma once
// The memory cap of a task (ReadOptions::memoryCap, `--mem-cap-gib`), checked against an estimate
// before the task allocates: the estimate lists its buffers so that a refusal says what it would
// need and for what. Estimate functions live beside the code that allocates
// (the CPU renderer's memory plan in render/cpu/cpu_renderer_memory.cpp, the CUDA renderer's in
// render/cuda/cuda_memory.cpp, mri::pipelineFootprint); this is only the arithmetic and the message.
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace ll {

struct MemoryItem {
  std::string what;          // "gradients", "volume", ...
  std::uint64_t bytes = 0;
};

struct MemoryEstimate {
  std::vector<MemoryItem> items;
  std::uint64_t total() const {
    std::uint64_t t = 0;
    for (const auto& i : items)
      t = i.bytes > std::numeric_limits<std::uint64_t>::max() - t ? std::numeric_limits<std::uint64_t>::max() : t + i.bytes;
    return t;
  }
};

// "1.50 GiB", "12.3 MiB", "512 bytes".
inline std::string formatBytes(std::uint64_t b) {
  char s[48];
  if (b >= (std::uint64_t(1) << 30)) std::snprintf(s, sizeof s, "%.2f GiB", double(b) / double(1ull << 30));
  else if (b >= (std::uint64_t(1) << 20)) std::snprintf(s, sizeof s, "%.1f MiB", double(b) / double(1ull << 20));
  else std::snprintf(s, sizeof s, "%llu bytes", (unsigned long long)b);
  return s;
}

// Throws InputError(context, field, "<task> needs T (a x + b y ...), over <limitText>") when the
// estimate is over `limit` (limitText says what the limit is: a cap, a device's free memory).
inline void checkMemoryLimit(const MemoryEstimate& e, std::uint64_t limit, const std::string& task,
                             const std::string& limitText, const std::string& context = {},
                             const std::string& field = "memory") {
  const std::uint64_t t = e.total();
  if (t <= limit) return;
  std::string parts;
  for (const auto& i : e.items)
    if (i.bytes > 0) parts += (parts.empty() ? "" : " + ") + i.what + " " + formatBytes(i.bytes);
  throw InputError(context, field, task + " needs " + formatBytes(t) + " (" + parts + "), over " + limitText);
}

// Throws InputError(context, "memory", "<task> needs T (a x + b y ...), over the memory cap of C")
// when the estimate is over the cap.
inline void checkMemoryCap(const MemoryEstimate& e, std::uint64_t cap, const std::string& task,
                           const std::string& context = {}) {
  checkMemoryLimit(e, cap, task, "the memory cap of " + formatBytes(cap) + " (--mem-cap-gib)", context);
}

}  // namespace ll
