#pragma once
// The benchmarks' allocator setting: glibc keeps freed heap at the top and
// serves large blocks from the heap instead of fresh mmaps, so a stage that
// allocates and frees large buffers every iteration is timed without the
// page faults of faulting them back (BM_BuildModel, 2026-12-13: 13.6-18.5
// ms with glibc's defaults, 5.1-6.2 ms with this). graspcell's main sets
// the top pad only (src/cli/main.cpp); glibc's mmap threshold rises as
// such blocks are freed, so a long run mostly reaches the same state.
#include <malloc.h>

namespace graspcell::bench {

inline void keep_freed_heap() {
  mallopt(M_TOP_PAD, 64 << 20);
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
}

}  // namespace graspcell::bench
