#pragma once
// The process's heap policy, set once at the start of a command (cli/main.cpp). The numbers
// are a 2^18-sample workspace's and a table1's on the CI kind of machine (2-vCPU VM): there a
// page's first touch costs 9–10 µs (the host fills its page tables too: 10 ms for 4 MB, fresh
// mapping or one just unmapped alike), about 15 % of a workspace run's time.
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "model/util/thread_heap.hpp"

namespace foldhand::cli {

// What configure_heap did, for its test.
struct HeapSetup {
  bool huge_pages = false;  // the heap's top was marked for transparent huge pages
  uintptr_t huge_begin = 0, huge_end = 0;
};

// True when the kernel gives transparent huge pages to memory that asks for them.
inline bool huge_pages_on_request() {
  std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  std::getline(f, line);
  return line.find("[always]") != std::string::npos || line.find("[madvise]") != std::string::npos;
}

inline HeapSetup configure_heap() {
  HeapSetup r;
  // glibc gives freed blocks above its mmap threshold, and heap tops above its trim threshold,
  // back to the kernel. The grasp analysis and the workspace allocate and free 0.1–1 MB arrays
  // per block of samples, so every block paid its page faults again (issue 18: a 2-thread
  // `table1 --samples 100000` took 17 100 faults and 1.46 s CPU; with these two settings 6 500
  // and 1.32 s, perf stat, same run). Setting either alone makes it worse: the fixed mmap
  // threshold ends glibc's own adaptation of both. Memory kept is reused by the next block.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#if defined(__GLIBC__) && defined(MADV_HUGEPAGE)
  // What is left are first touches: 1 900 faults in a one-thread workspace run, 2 900 with two
  // threads (the second thread's buffers), 4 200 in a table1. A 2 MB transparent huge page costs
  // one fault, 0.3 µs per 4 KB (measured, 5 of 6 trials; the sixth 8 µs): the heap grows once
  // by 64 MB, marked for huge pages, and parallel_for's workers mark their own arenas
  // (model/util/thread_heap.hpp). glibc's tunable glibc.malloc.hugetlb=1 does the same, but only
  // from the environment. Faults then: 220 / 233 / 257, as many as `--version` takes; time:
  // bench/workspace_numpy.py, the note of issue 18. Untouched heap costs nothing; without THP,
  // or with a heap that cannot grow by brk, everything stays as it was.
  if (!huge_pages_on_request()) return r;
  constexpr uintptr_t kHuge = uintptr_t(2) << 20, kPage = 4096;
  constexpr size_t kGrowth = size_t(64) << 20;
  mallopt(M_TOP_PAD, static_cast<int>(kGrowth));
  const auto before = reinterpret_cast<uintptr_t>(sbrk(0));
  // More than the top chunk holds: the heap grows by it and the pad. (volatile: a malloc whose
  // result is only freed may be left out by the compiler.)
  void* volatile p = malloc(size_t(1) << 20);
  const auto top = reinterpret_cast<uintptr_t>(static_cast<void*>(p));
  // glibc wrote the new top chunk's header just past p's block, already a 4 KB page: the 2 MB
  // range holding it can no longer take a huge page.
  const uintptr_t header = top + malloc_usable_size(p);
  const auto after = reinterpret_cast<uintptr_t>(sbrk(0)) & ~(kPage - 1);
  free(p);
  const uintptr_t begin = (before + kHuge - 1) & ~(kHuge - 1);
  const uintptr_t first_huge = std::max(begin, (header + kHuge) & ~(kHuge - 1));
  if (before == reinterpret_cast<uintptr_t>(reinterpret_cast<void*>(-1)) ||
      after <= first_huge + kHuge ||
      madvise(reinterpret_cast<void*>(begin), after - begin, MADV_HUGEPAGE) != 0)
    return r;
  r.huge_pages = true;
  r.huge_begin = first_huge;
  r.huge_end = after;
  model::huge_page_thread_heaps() = true;  // parallel_for's workers mark their own arenas
  // The top chunk starts where p was, below the first whole huge page: a block kept from there
  // to it (never touched, so it costs no memory) makes the allocations that follow start on huge
  // pages. Without it the first 2 MB of buffers took 4 KB faults (≈ 500 in half the runs).
  void* const keep = malloc(first_huge - top - 4 * sizeof(size_t));
  if (reinterpret_cast<uintptr_t>(keep) != top) free(keep);  // not where expected: give it back
#endif
  return r;
}

}  // namespace foldhand::cli
