#pragma once
// Transparent huge pages for big buffers.
#include <cstddef>

namespace ll {

// Asks the kernel to back the 2 MiB-aligned part of [p, p + bytes) with 2 MiB pages (Linux
// transparent huge pages, madvise mode: Debian's default). Call it before the buffer is first
// written: the first touch then takes one page fault per 2 MiB instead of one per 4 KiB. On the
// 2-core VM, touching 266 MB took 40-600 ms instead of 1.5 s; the volume buffer, the fine
// skipping grid and the gradient grids use it. Buffers under 4 MiB and other systems: nothing.
void adviseHugePages(void* p, std::size_t bytes) noexcept;

}  // namespace ll
