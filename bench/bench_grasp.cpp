// Grasp analysis throughput: postures (statics + wrench balance + metrics) per second, and one
// Table I cell, on the default hand.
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
