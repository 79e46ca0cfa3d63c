// One design edit as the optimiser and sweeps make it per evaluation: set_hand_parameters with
// two values (an index phalanx length and the palm's layer offset) on the built-in hand, through
// the typed setter (the schema's field table, then validate_hand on the struct) against the former
// route through the canonical YAML file (write, edit the tree, emit, re-read), kept in
// tests/hand/hand_parameter_roundtrip.hpp. Also one read (get_hand_parameter) each way.
#include <benchmark/benchmark.h>

#include "model/hand/default_hand.hpp"
#include "model/hand/hand_parameter.hpp"
#include "tests/hand/hand_parameter_roundtrip.hpp"

namespace fm = foldhand::model;

namespace {

const std::vector<fm::HandParameterValue> kEdit = {{"fingers[index].phalanges[0].length_mm", 47.5},
                                                   {"palm.layer_offset_d_mm", 6.0}};

void BM_SetTyped(benchmark::State& state) {
  const fm::Hand h = fm::default_hand();
  for (auto _ : state) benchmark::DoNotOptimize(fm::set_hand_parameters(h, kEdit));
}
BENCHMARK(BM_SetTyped);

void BM_SetYamlRoundTrip(benchmark::State& state) {
  const fm::Hand h = fm::default_hand();
  for (auto _ : state)
    benchmark::DoNotOptimize(foldhand::testing::roundtrip::set_hand_parameters(h, kEdit));
}
BENCHMARK(BM_SetYamlRoundTrip);

void BM_GetTyped(benchmark::State& state) {
  const fm::Hand h = fm::default_hand();
  for (auto _ : state)
    benchmark::DoNotOptimize(
        fm::get_hand_parameter(h, "fingers[thumb].base.spring.rate_nmm_per_rad"));
}
BENCHMARK(BM_GetTyped);

void BM_GetYamlRoundTrip(benchmark::State& state) {
  const fm::Hand h = fm::default_hand();
  for (auto _ : state)
    benchmark::DoNotOptimize(foldhand::testing::roundtrip::get_hand_parameter(
        h, "fingers[thumb].base.spring.rate_nmm_per_rad"));
}
BENCHMARK(BM_GetYamlRoundTrip);

}  // namespace

BENCHMARK_MAIN();
