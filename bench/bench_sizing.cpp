// Time to size the default hand's springs and tendons (optimize/sizing): five per-finger Ipopt
// programs with exact Jet derivatives. Before the timings it prints the default hand's sizing as
// the Markdown table of optimize/sizing/README.md (the tests check the solution's structure
// against the model, tests/sizing/sizing_test.cpp; this is where its figures come from).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>
#include <vector>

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

std::string joined(const std::vector<double>& v, double scale, const char* format) {
  std::string s;
  char buf[32];
  for (size_t i = 0; i < v.size(); ++i) {
    std::snprintf(buf, sizeof buf, format, v[i] * scale);
    s += (i ? ", " : "") + std::string(buf);
  }
  return s;
}

void print_default_hand_sizing() {
  const auto r = optimize::sizing::size_springs_and_tendons(model::default_hand(), {});
  std::printf("| finger | k before → after (N/m) | R (mm) | T (N) | servo torque (N·m) |\n");
  std::printf("| --- | --- | --- | --- | --- |\n");
  for (const auto& f : r.fingers)
    std::printf("| %s | %s → %s | %.2f → %.2f | %.2f → %.2f | %.3f → %.3f |\n", f.finger.c_str(),
                joined(f.dorsal_rate_before_n_per_m, 1, "%.0f").c_str(),
                joined(f.dorsal_rate_n_per_m, 1, "%.1f").c_str(), f.pulley_radius_before_m * 1e3,
                f.pulley_radius_m * 1e3, f.tendon_tension_before_n, f.tendon_tension_n,
                f.servo_torque_before_nm, f.servo_torque_nm);
  std::printf("%s\n\n", r.status.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  print_default_hand_sizing();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
