// Time to size the default hand's springs and tendons (optimize/sizing): five per-finger Ipopt
// programs with exact Jet derivatives.
#include <benchmark/benchmark.h>

#include "model/hand/default_hand.hpp"
#include "optimize/sizing/sizing.hpp"

namespace {

using namespace foldhand;

void BM_SizeDefaultHand(benchmark::State& state) {
  const model::Hand hand = model::default_hand();
  const optimize::sizing::SizingOptions opt;
  for (auto _ : state) {
    const auto r = optimize::sizing::size_springs_and_tendons(hand, opt);
    if (!r.converged) state.SkipWithError(r.status.c_str());
    benchmark::DoNotOptimize(r.fingers.data());
  }
}
BENCHMARK(BM_SizeDefaultHand)->Unit(benchmark::kMillisecond);

void BM_SizeOneFinger(benchmark::State& state) {
  const model::Hand hand = model::default_hand();
  optimize::sizing::SizingOptions opt;
  opt.fingers = {"index"};
  for (auto _ : state) {
    const auto r = optimize::sizing::size_springs_and_tendons(hand, opt);
    benchmark::DoNotOptimize(r.fingers.data());
  }
}
BENCHMARK(BM_SizeOneFinger)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
