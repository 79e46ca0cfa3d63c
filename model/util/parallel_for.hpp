#pragma once
// Runs f(i) for i in [0, n) on `threads` threads. Each index runs exactly once and writes to its
// own slot, so results do not depend on scheduling or thread count.
#include <atomic>
#include <thread>
#include <vector>

namespace foldhand::model::inline util {

template <typename F>
void parallel_for(int n, int threads, F f) {
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int i = next++; i < n; i = next++) f(i);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
}

// 0 → all hardware threads.
inline int resolve_threads(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? static_cast<int>(hw) : 1;
}

}  // namespace foldhand::model::inline util
