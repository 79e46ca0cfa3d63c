// Grasp analysis, issue 18 aim 4: Table I at 10^5 postures per cell, and the efficiency of the
// adaptive estimator against the plain one (model/grasp/grasp_workspace.hpp).
//
// mode 0: plain estimator without the certified pre-filter (the code before issue 18 aim 4),
// mode 1: plain with the pre-filter (the default; identical results), mode 2: adaptive (opt-in),
// mode 3: refined (opt-in; the plain postures, then 10 % more near P's hull for η only).
//  - table1_1e5/mode/threads: `compute_table1` on the default hand, every cell at 10^5
//    postures (the fold table solved once outside the timed loop), wall time.
//  - estimator_efficiency/<cell>/mode: the same cell run with `seeds` independent seeds
//    on one thread; counters: the mean and the spread (sd over seeds) of η, MSSV and MVM, CPU
//    seconds per run, and sd·√CPU-s (the error one CPU-second buys is sd_1s = sd·√CPU-s; smaller
//    is better). The adaptive/plain ratio of eta_sd_sqrt_cpu is the figure issue 18 asks to halve.
//    η's hull estimate is biased low at finite N (it converges from below: plain (1,5) F gives
//    0.17, 0.21, 0.32, 0.37 at 2.5·10^4, 10^5, 4·10^5, 1.6·10^6), so the means are reported too.
//
// Figures (Release; 2 shared cores, load average 6-8 from other helpers' builds, nice 19, so wall
// times are several times an idle machine's and only the CPU columns compare; 15:45-15:50 17 Dec):
//   table1_1e5, 1 thread, CPU s:   mode 0 6.0, mode 1 4.8 (interleaved CLI runs 6.6 -> 3.3-4.9)
//   callgrind, table1 2·10^4/cell, 1 thread: 9.00 G instructions (1736c2a CLI) -> 6.71 G
//   estimator_efficiency, 10^5 postures, 8 seeds, CPU s per run | eta sd·√CPU-s:
//     (1..5) F    mode 0 0.90 | 0.0167   mode 1 0.48 | 0.0122   mode 2 0.74 | 0.0391
//     (1,2,3) U   mode 0 0.36 | 0.0087   mode 1 0.25 | 0.0073   mode 2 0.32 | 0.0120
//     (1,5) F     mode 0 0.33 | 0.0124   mode 1 0.21 | 0.0100   mode 2 0.41 | 0.0134
//   Modes 0 and 1 give the same η, MSSV and MVM for every seed (the pre-filter is certified), so
//   the error per CPU-second falls by √(CPU ratio): 16-27 %, not the factor 2 issue 18 asks.
//   The adaptive estimator has 30-45× the instances but a larger spread of η and MSSV/MVM (its
//   weights are very uneven), so it is worse on every metric and stays opt-in.
// Refined against plain (18 Dec 02:26, idle, 1 thread, 8 seeds), CPU s per run | η mean ± sd:
//   cell        plain 1e5              plain 4e5             plain 1.6e6           refined 1e5
//   (1..5) F    0.350 | 0.546 ± 0.018  1.41 | 0.639 ± 0.017  5.28 | 0.696 ± 0.012  0.611 | 0.775
//   (1,2,3) U   0.175 | 0.236 ± 0.015  0.66 | 0.323 ± 0.021  2.67 | 0.393 ± 0.014  0.252 | 0.417
//   (1,5) F     0.157 | 0.250 ± 0.022  0.60 | 0.315 ± 0.020  2.39 | 0.356 ± 0.010  0.239 | 0.359
//   refined 1e5 sd: 0.011, 0.010, 0.014; refined 4e5: 2.39 | 0.830 ± 0.012, 1.00 | 0.478 ± 0.011,
//   0.94 | 0.414 ± 0.020. Both are lower bounds of one limit, and the bias dominates the spread:
//   refined at 1e5 is above plain at 1.6e6 in every cell for a ninth of its CPU, with a smaller
//   spread (sd·√CPU-s 0.0087, 0.0050, 0.0069 against plain's 0.0104, 0.0061, 0.0086 at 1e5).
#include <benchmark/benchmark.h>

#include <cmath>
#include <ctime>
#include <vector>

#include "model/grasp/grasp_workspace.hpp"
#include "model/hand/default_hand.hpp"
#include "model/palm/palm_table.hpp"
#include "studies/table1/table1.hpp"

using namespace foldhand;
using namespace foldhand::model;
using namespace foldhand::model::grasp;

namespace {

const Hand& hand() {
  static const Hand h = default_hand();
  return h;
}
const PalmTable& table() {
  static const PalmTable t = palm_fold_table(hand(), 65);
  return t;
}

void table1_1e5(benchmark::State& state) {
  studies::Table1Options o;
  o.grasp.samples = 100000;
  o.grasp.estimator = state.range(0) == 2   ? GraspEstimator::kAdaptive
                      : state.range(0) == 3 ? GraspEstimator::kRefined
                                            : GraspEstimator::kPlain;
  if (state.range(0) == 0) o.grasp.prefilter_iterations = -1;
  o.grasp.threads = static_cast<int>(state.range(1));
  table();
  uint64_t instances = 0;
  for (auto _ : state) {
    const studies::Table1 t = studies::compute_table1(hand(), o, &table());
    instances = 0;
    for (const auto& r : t.rows)
      for (const auto* c : {&r.u, &r.f})
        if (c->computed()) instances += c->result.instances;
  }
  state.counters["instances"] = static_cast<double>(instances);
  state.SetLabel(grasp_estimator_name(o.grasp.estimator));
}
BENCHMARK(table1_1e5)
    ->ArgNames({"mode", "threads"})
    ->Args({0, 2})
    ->Args({1, 2})
    ->Args({2, 2})
    ->Args({3, 2})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

struct Moments {
  double sum = 0, sum2 = 0;
  int n = 0;
  void add(double x) {
    sum += x;
    sum2 += x * x;
    ++n;
  }
  double mean() const { return n ? sum / n : 0; }
  double sd() const {
    return n > 1 ? std::sqrt(std::max(0.0, (sum2 - sum * sum / n) / (n - 1))) : 0;
  }
};

void estimator_efficiency(benchmark::State& state, std::vector<int> fingers, PalmMode palm) {
  const int mode = static_cast<int>(state.range(0));
  const int seeds = static_cast<int>(state.range(1));
  GraspOptions o;
  o.samples = state.range(2) > 0 ? static_cast<uint64_t>(state.range(2)) * 1000 : 100000;
  o.threads = 1;
  o.estimator = mode == 2   ? GraspEstimator::kAdaptive
                : mode == 3 ? GraspEstimator::kRefined
                            : GraspEstimator::kPlain;
  if (mode == 0) o.prefilter_iterations = -1;
  table();
  Moments eta, mssv, mvm, inst;
  double cpu = 0;
  for (auto _ : state) {
    for (int s = 0; s < seeds; ++s) {
      o.seed = 1000 + static_cast<uint64_t>(s);
      const std::clock_t c0 = std::clock();
      const GraspResult r = grasp_analysis(hand(), {fingers, palm}, o, &table());
      cpu += double(std::clock() - c0) / CLOCKS_PER_SEC;
      eta.add(r.eta);
      mssv.add(r.quality.ssv.mean);
      mvm.add(r.quality.vm.mean);
      inst.add(static_cast<double>(r.instances));
    }
  }
  const double cpu_run = cpu / eta.n;
  state.counters["cpu_s_per_run"] = cpu_run;
  state.counters["instances"] = inst.mean();
  state.counters["eta_mean"] = eta.mean();
  state.counters["eta_sd"] = eta.sd();
  state.counters["eta_sd_sqrt_cpu"] = eta.sd() * std::sqrt(cpu_run);
  state.counters["mssv_mean"] = mssv.mean();
  state.counters["mssv_sd_sqrt_cpu"] = mssv.sd() * std::sqrt(cpu_run);
  state.counters["mvm_mean"] = mvm.mean();
  state.counters["mvm_sd_sqrt_cpu"] = mvm.sd() * std::sqrt(cpu_run);
  state.SetLabel(grasp_estimator_name(o.estimator));
}

// Every cell: the four estimators at 10^5 postures, plain and refined at 4·10^5, plain at 1.6·10^6.
void estimator_runs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"mode", "seeds", "ksamples"});
  for (const auto& a : std::vector<std::vector<int64_t>>{{0, 8, 100},
                                                         {1, 8, 100},
                                                         {2, 8, 100},
                                                         {3, 8, 100},
                                                         {1, 8, 400},
                                                         {3, 8, 400},
                                                         {1, 8, 1600}})
    b->Args(a);
  b->Iterations(1)->Unit(benchmark::kSecond);
}

}  // namespace

BENCHMARK_CAPTURE(estimator_efficiency, five_F, std::vector<int>{0, 1, 2, 3, 4}, PalmMode::kFolding)
    ->Apply(estimator_runs);
BENCHMARK_CAPTURE(estimator_efficiency, thumb_index_middle_U, std::vector<int>{0, 1, 2},
                  PalmMode::kAdducted)
    ->Apply(estimator_runs);
BENCHMARK_CAPTURE(estimator_efficiency, thumb_little_F, std::vector<int>{0, 4}, PalmMode::kFolding)
    ->Apply(estimator_runs);

BENCHMARK_MAIN();
