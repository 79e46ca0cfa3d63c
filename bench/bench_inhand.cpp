// One in-hand rotation run (Sec. III.C) with the 65 mm / 11 g object: grasp search, stage G and
// the palm steps (until the grasp is lost) on the tripod-thumb example hand and on the built-in
// hand (which grasps it since version 0.5; before, the search alone ran to its reported failure).
// model/inhand/README.md.
#include <benchmark/benchmark.h>

#include <cmath>
#include <stdexcept>

#include "model/hand/default_hand.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/inhand/inhand_simulation.hpp"

static void BM_InHand65(benchmark::State& state) {
  // Argument 1: examples/hands/tripod_thumb.yaml; 0: the built-in hand as it is.
  const foldhand::model::Hand hand =
      state.range(0) == 1 ? foldhand::model::load_hand_file(std::string(FOLDHAND_SOURCE_DIR) +
                                                            "/examples/hands/tripod_thumb.yaml")
                          : foldhand::model::default_hand();
  namespace ih = foldhand::model::inhand;
  bool grasped = false;
  for (auto _ : state) {
    try {
      const ih::InHandResult r = ih::simulate_inhand(hand, {0.065, 0.011});
      benchmark::DoNotOptimize(r.rotation_rad);
      grasped = true;
    } catch (const std::invalid_argument&) {
      grasped = false;
    }
  }
  state.SetLabel(grasped ? "grasp, stage G and palm steps" : "grasp search only (no grasp found)");
}
BENCHMARK(BM_InHand65)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
