// One in-hand rotation run (Sec. III.C): grasp search, stage G and the 10 palm steps on the
// opposed-thumb example hand with the 65 mm / 11 g object. While the grasp search finds no grasp
// (model/inhand/README.md) this times the search up to its reported failure.
#include <benchmark/benchmark.h>

#include <cmath>
#include <stdexcept>

#include "model/hand/default_hand.hpp"
#include "model/inhand/inhand_simulation.hpp"

static void BM_InHand65(benchmark::State& state) {
  // examples/hands/opposed_thumb.yaml: the default hand with the thumb mount yawed 180°.
  auto hand = foldhand::model::default_hand();
  hand.fingers[0].mount.rpy_rad = Eigen::Vector3d(0, 0, M_PI);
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
  state.SetLabel(grasped ? "full 10-step simulation" : "grasp search only (no grasp found)");
}
BENCHMARK(BM_InHand65)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
