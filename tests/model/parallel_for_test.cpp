// parallel_for (model/util/parallel_for.hpp): every index once, whatever the thread count, and
// workers that end up with the process's CPU affinity (they are created with a narrower one, a
// hint that puts them on another CPU at once).
#include "model/util/parallel_for.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#if defined(__linux__)
#include <sched.h>
#endif

namespace foldhand::model {
namespace {

TEST(ParallelFor, RunsEveryIndexExactlyOnce) {
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (const int threads : {1, 2, 3, hw, hw + 3}) {
    for (const int n : {0, 1, 2, 1000}) {
      std::vector<std::atomic<int>> count(static_cast<size_t>(n));
      parallel_for(n, threads, [&](int i) { count[static_cast<size_t>(i)]++; });
      for (int i = 0; i < n; ++i)
        EXPECT_EQ(count[static_cast<size_t>(i)].load(), 1) << "threads " << threads << ", i " << i;
    }
  }
}

TEST(ParallelFor, UsesTheRequestedThreads) {
  // Each index waits until `threads` distinct threads have arrived (or a long time has passed),
  // so all of them must be running at once.
  const int threads = 3;
  std::mutex m;
  std::set<std::thread::id> seen;
  std::atomic<int> arrived{0};
  parallel_for(threads, threads, [&](int) {
    {
      const std::lock_guard<std::mutex> lock(m);
      seen.insert(std::this_thread::get_id());
    }
    arrived++;
    for (int k = 0; k < 20000 && arrived.load() < threads; ++k)
      std::this_thread::sleep_for(std::chrono::microseconds(100));
  });
  EXPECT_EQ(seen.size(), static_cast<size_t>(threads));
}

#if defined(__linux__)
TEST(ParallelFor, WorkersKeepTheProcessAffinity) {
  cpu_set_t parent;
  ASSERT_EQ(sched_getaffinity(0, sizeof parent, &parent), 0);
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::mutex m;
  std::vector<cpu_set_t> seen;
  parallel_for(4 * (hw + 2), hw + 2, [&](int) {
    cpu_set_t mine;
    ASSERT_EQ(sched_getaffinity(0, sizeof mine, &mine), 0);
    const std::lock_guard<std::mutex> lock(m);
    seen.push_back(mine);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));  // let every worker take some
  });
  ASSERT_FALSE(seen.empty());
  for (const cpu_set_t& s : seen) {
    EXPECT_TRUE(CPU_EQUAL(&s, &parent)) << CPU_COUNT(&s) << " CPUs of " << CPU_COUNT(&parent);
  }
}
#endif

}  // namespace
}  // namespace foldhand::model
