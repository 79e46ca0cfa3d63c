#pragma once
// Transparent huge pages for a worker thread's own malloc arena (parallel_for calls this first in
// every worker). Why huge pages: cli/heap_setup.hpp, which marks the main heap and turns this on;
// off (the default, e.g. in the tests' and benches' processes) it does nothing.
//
// glibc gives each new thread an arena of its own, in a heap it maps 64 MB aligned (arena.c,
// HEAP_MAX_SIZE on 64-bit), so the 64 MB-aligned range holding the thread's first block is that
// heap; marking it lets its first touches fault 2 MB at a time. (One arena for all threads,
// M_ARENA_MAX 1, would have put every allocation on the marked main heap, but a 2-thread table1
// then spent 10 % more CPU waiting on the arena's lock.) If the range were something else,
// MADV_HUGEPAGE would only make anonymous memory there eligible for huge pages: harmless.
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <vector>

#if defined(__linux__) && defined(__GLIBC__)
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace foldhand::model::inline util {

inline std::atomic<bool>& huge_page_thread_heaps() {
  static std::atomic<bool> on{false};
  return on;
}

// The range marked, [begin, end), or an empty one.
struct HeapRange {
  uintptr_t begin = 0, end = 0;
};

inline HeapRange mark_thread_heap_for_huge_pages() {
#if defined(__linux__) && defined(__GLIBC__) && defined(MADV_HUGEPAGE)
  if (!huge_page_thread_heaps().load(std::memory_order_relaxed)) return {};
  constexpr uintptr_t kHeapMax = uintptr_t(64) << 20, kHuge = uintptr_t(2) << 20;
  void* volatile p = std::malloc(64);  // the thread's first block: its arena exists from here
  const uintptr_t at = reinterpret_cast<uintptr_t>(static_cast<void*>(p));
  // A block below the break is on the main heap (the thread was given the main arena: glibc's
  // arena count is capped), which cli/heap_setup.hpp has marked already.
  if (at == 0 || at < reinterpret_cast<uintptr_t>(sbrk(0))) {
    std::free(p);
    return {};
  }
  struct Free {
    void* p;
    ~Free() { std::free(p); }
  } const free_p{p};  // after the block below: freed first, p would only go to the thread's cache
  const uintptr_t begin = at & ~(kHeapMax - 1);
  // Once per heap: arenas outlive their threads and are handed to later ones.
  static std::mutex mutex;
  static std::vector<uintptr_t> marked;
  const std::lock_guard<std::mutex> lock(mutex);
  if (std::find(marked.begin(), marked.end(), begin) != marked.end()) return {};
  marked.push_back(begin);
  // Mapped but not yet writable parts are marked too (the arena grows into them); madvise
  // reports unmapped parts (ENOMEM) after marking the rest.
  madvise(reinterpret_cast<void*>(begin), kHeapMax, MADV_HUGEPAGE);
  // The heap's first 2 MB already has a 4 KB page (the arena's header): a block kept from the
  // top chunk to the boundary (never touched: no memory) puts what follows on huge pages, as
  // cli/heap_setup.hpp does on the main heap. Without it a worker paid ≈ 500 4 KB faults there.
  const uintptr_t boundary = (at + kHuge - 1) & ~(kHuge - 1);
  if (boundary > at + 8192) {
    void* const keep = std::malloc(boundary - at - 4096);  // from the top chunk, just after p
    const auto k = reinterpret_cast<uintptr_t>(keep);
    if (k < at || k > at + 4096) std::free(keep);  // not where expected: give it back
  }
  return {begin, begin + kHeapMax};
#else
  return {};
#endif
}

}  // namespace foldhand::model::inline util
