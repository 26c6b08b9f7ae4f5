#pragma once
// parallelFor over [0, n) in chunks on `threads` workers (0 = all cores). The thread count is
// passed in (no globals); TBB stays inside parallel.cpp.
#include <cstdint>
#include <functional>

namespace ll::mri {

void parallelFor(std::int64_t n, int threads, const std::function<void(std::int64_t begin, std::int64_t end)>& body);

}  // namespace ll::mri
