#pragma once
// Runs f(i) for i in [0, n) on `threads` threads. Each index runs exactly once and writes to its
// own slot, so results do not depend on scheduling or thread count.
#include <atomic>
#include <memory>
#include <thread>
#include <vector>

#include "model/util/thread_heap.hpp"

#if defined(__linux__)
#include <pthread.h>
#include <sched.h>
#endif

namespace foldhand::model::inline util {

namespace detail {

// A worker thread placed on a CPU other than its creator's. Linux queues a new thread on its
// creator's CPU, and an idle CPU takes it over only at the busy one's next scheduler tick: while
// the creator computed, the worker waited 0.8–4 ms for a CPU (2-vCPU VM, HZ 250, a test program
// timing the worker's first instruction; a 2^18-sample workspace on two threads takes ≈ 75 ms).
// Created with its affinity set to CPUs not yet used, it started within 0.1–0.4 ms, and ran in
// parallel with its creator at once. Its first act restores the affinity it would have had, so
// the scheduler stays free to move it.
class Worker {
 public:
  template <typename F>
  Worker(F& body, [[maybe_unused]] int index) {
#if defined(__linux__)
    cpu_set_t allowed;
    if (sched_getaffinity(0, sizeof allowed, &allowed) == 0) {
      cpu_set_t hint = allowed;
      // Skip the creator's CPU and one more per worker created before this one.
      const int here = sched_getcpu();
      if (here >= 0 && here < CPU_SETSIZE) CPU_CLR(here, &hint);
      for (int cpu = 0, skipped = 0; cpu < CPU_SETSIZE && skipped < index; ++cpu)
        if (CPU_ISSET(cpu, &hint)) CPU_CLR(cpu, &hint), ++skipped;
      if (CPU_COUNT(&hint) > 0) {
        auto start = std::make_unique<Start<F>>(Start<F>{&body, allowed});
        pthread_attr_t attr;
        if (pthread_attr_init(&attr) == 0) {
          native_ = pthread_attr_setaffinity_np(&attr, sizeof hint, &hint) == 0 &&
                    pthread_create(&handle_, &attr, &Start<F>::run, start.get()) == 0;
          pthread_attr_destroy(&attr);
        }
        if (native_) {
          start.release();  // the thread owns it now
          return;
        }
      }
    }
#endif
    thread_ = std::thread([&body] {
      mark_thread_heap_for_huge_pages();
      body();
    });
  }
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;
  ~Worker() {
#if defined(__linux__)
    if (native_) {
      pthread_join(handle_, nullptr);
      return;
    }
#endif
    if (thread_.joinable()) thread_.join();
  }

 private:
#if defined(__linux__)
  template <typename F>
  struct Start {
    F* body;
    cpu_set_t allowed;
    static void* run(void* p) {
      std::unique_ptr<Start> s(static_cast<Start*>(p));
      pthread_setaffinity_np(pthread_self(), sizeof s->allowed, &s->allowed);
      mark_thread_heap_for_huge_pages();
      (*s->body)();
      return nullptr;
    }
  };
  pthread_t handle_{};
  bool native_ = false;  // handle_ is the thread (else thread_)
#endif
  std::thread thread_;
};

}  // namespace detail

template <typename F>
void parallel_for(int n, int threads, F f) {
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int i = next++; i < n; i = next++) f(i);
  };
  {
    std::vector<std::unique_ptr<detail::Worker>> pool;
    for (int t = 1; t < threads; ++t)
      pool.push_back(std::make_unique<detail::Worker>(worker, t - 1));
    worker();
  }  // joined here
}

// 0 → all hardware threads.
inline int resolve_threads(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? static_cast<int>(hw) : 1;
}

}  // namespace foldhand::model::inline util
