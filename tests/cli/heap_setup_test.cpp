// The CLI's heap policy (cli/heap_setup.hpp, model/util/thread_heap.hpp): where the kernel gives
// transparent huge pages on request, a large buffer allocated after configure_heap() — on the
// main thread, or on a parallel_for worker — is backed by 2 MB pages: touching 8 MB costs a
// handful of page faults instead of 2 048. Where it does not, nothing is marked. Each case runs
// in a child process (gtest's EXPECT_EXIT), as the policy is process-wide.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli/heap_setup.hpp"
#include "model/util/parallel_for.hpp"

namespace foldhand::cli {
namespace {

constexpr size_t kBytes = size_t(8) << 20;  // 2 048 pages of 4 KB

// Minor faults of this thread while it writes one byte per 4 KB of a fresh kBytes buffer.
long faults_touching_a_buffer() {
  std::vector<char>* v = new std::vector<char>();
  v->reserve(kBytes);
  rusage before{}, after{};
  getrusage(RUSAGE_THREAD, &before);
  char* p = v->data();
  for (size_t i = 0; i < kBytes; i += 4096) p[i] = 1;
  getrusage(RUSAGE_THREAD, &after);
  delete v;
  return after.ru_minflt - before.ru_minflt;
}

// Exit code 0 when the outcome matches what the kernel offers, else 1 (the reason on stderr).
[[noreturn]] void check_and_exit(bool worker) {
  const HeapSetup r = configure_heap();
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer's allocator does not grow the brk heap: nothing to mark.
  std::fprintf(stderr, "ASan: huge_pages %d\n", r.huge_pages);
  std::_Exit(r.huge_pages ? 1 : 0);
#endif
  if (!huge_pages_on_request()) {
    std::fprintf(stderr, "no THP on request: huge_pages %d\n", r.huge_pages);
    std::_Exit(r.huge_pages ? 1 : 0);
  }
  if (!r.huge_pages || r.huge_end - r.huge_begin < (size_t(32) << 20)) {
    std::fprintf(stderr, "heap not marked\n");
    std::_Exit(1);
  }
  long faults = 0;
  if (worker) {
    // Index 1 on the worker (index 0, the caller, waits for it): the worker's own arena.
    std::atomic<bool> done{false};
    model::parallel_for(2, 2, [&](int i) {
      if (i == 0) {
        while (!done.load()) std::this_thread::yield();
      } else {
        faults = faults_touching_a_buffer();
        done = true;
      }
    });
  } else {
    faults = faults_touching_a_buffer();
  }
  std::fprintf(stderr, "%s: %ld faults for 2048 pages\n", worker ? "worker" : "main", faults);
  std::_Exit(faults < 256 ? 0 : 1);
}

TEST(HeapSetup, MainThreadBuffersLandOnHugePages) {
  EXPECT_EXIT(check_and_exit(false), ::testing::ExitedWithCode(0), "");
}

TEST(HeapSetup, WorkerBuffersLandOnHugePages) {
  EXPECT_EXIT(check_and_exit(true), ::testing::ExitedWithCode(0), "");
}

TEST(HeapSetup, WithoutTheSetupEveryPageFaults) {
  // The control: the same touch without configure_heap() pays a fault per 4 KB page (allowing
  // for the kernel's fault-around and for THP set to "always").
  EXPECT_EXIT(
      {
        const long f = faults_touching_a_buffer();
        std::fprintf(stderr, "%ld faults\n", f);
        const bool always = [] {
          std::ifstream s("/sys/kernel/mm/transparent_hugepage/enabled");
          std::string line;
          std::getline(s, line);
          return line.find("[always]") != std::string::npos;
        }();
        std::_Exit(always || f > 1024 ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace foldhand::cli
