// Grasp analysis throughput: postures (statics + wrench balance + metrics) per second, and one
// Table I cell, on the default hand.
//
// Figures (Release, 2 shared cores, load average ≈ 8 from other jobs, so wall times are ~2× an
// idle machine's; wall time per 2^14-posture cell, before → after the early-rejection work:
// analytic contact Jacobian, residual bound, dual-certificate stop, hull pre-filter):
//   five_fingers_F        1 thread 1105 → 346 ms, 2 threads 929 → 277 ms
//   thumb_index_middle_U  1 thread  796 → 107 ms, 2 threads 598 → 106 ms
// `foldhand table1 --samples 100000`: 25.7 s → 6.4 s user CPU (55 s → 14.7 s wall at ~1 free
// core); instances, MSSV and MVM identical, η equal to 2e-16.
#include <benchmark/benchmark.h>

#include "model/grasp/grasp_workspace.hpp"
#include "model/hand/default_hand.hpp"
#include "model/palm/palm_table.hpp"

using namespace foldhand::model;
using namespace foldhand::model::grasp;

namespace {

void grasp_cell(benchmark::State& state, std::vector<int> fingers, PalmMode palm) {
  const Hand h = default_hand();
  const PalmTable table = palm_fold_table(h, 65);  // outside the timed loop
  GraspOptions o;
  o.samples = static_cast<uint64_t>(state.range(0));
  o.threads = static_cast<int>(state.range(1));
  uint64_t instances = 0;
  for (auto _ : state) instances = grasp_analysis(h, {fingers, palm}, o, &table).instances;
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["instances"] = static_cast<double>(instances);
}

}  // namespace

BENCHMARK_CAPTURE(grasp_cell, five_fingers_F, std::vector<int>{0, 1, 2, 3, 4}, PalmMode::kFolding)
    ->Args({1 << 14, 1})
    ->Args({1 << 14, 2})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(grasp_cell, thumb_index_middle_U, std::vector<int>{0, 1, 2}, PalmMode::kAdducted)
    ->Args({1 << 14, 1})
    ->Args({1 << 14, 2})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
