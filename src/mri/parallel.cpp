#include "mri/parallel.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace ll::mri {

void parallelFor(std::int64_t n, int threads, const std::function<void(std::int64_t, std::int64_t)>& body) {
  if (n <= 0) return;
  if (threads == 1) { body(0, n); return; }
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, n),
                      [&](const tbb::blocked_range<std::int64_t>& r) { body(r.begin(), r.end()); });
  });
}

}  // namespace ll::mri
