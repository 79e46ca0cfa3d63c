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

#include <algorithm>
#include <random>
#include <vector>

#include "model/grasp/grasp_workspace.hpp"
#include "model/hand/default_hand.hpp"
#include "model/kinematics/forward_kinematics.hpp"
#include "model/palm/palm_table.hpp"
#include "model/statics/finger_statics.hpp"
#include "model/statics/paper_eq4.hpp"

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
// Eq. 4 against virtual work over the joint ranges (model/statics/README.md's table; the properties
// behind it are tested in tests/grasp/paper_eq4_test.cpp): uniform postures of every default
// finger at T = 5 N, virtual work with the constant r_k (arms 0) and with the routing's r_eff
// (arms 1). Counters: contact-state agreement on all and on distal phalanges (%), and the median
// and 90th percentile of |f − F| (N). Seeded, so the figures are the same on every run.
void paper_eq4_vs_virtual_work(benchmark::State& state) {
  const bool routing = state.range(0) == 1;
  const Hand h = default_hand();
  const double T = 5.0;
  double agree = 0, agree_distal = 0, median = 0, p90 = 0;
  for (auto _ : state) {
    std::mt19937 rng(15);
    long rows = 0, same = 0, distal = 0, distal_same = 0;
    std::vector<double> diff;
    for (int f = 0; f < 5; ++f)
      for (int trial = 0; trial < 2000; ++trial) {
        const Finger& finger = h.fingers[static_cast<size_t>(f)];
        std::vector<double> q(2 + finger.phalanges.size(), 0.0);
        for (size_t k = 0; k < finger.phalanges.size(); ++k)
          q[2 + k] = std::uniform_real_distribution<double>(finger.phalanges[k].joint_min_rad,
                                                            finger.phalanges[k].joint_max_rad)(rng);
        const PaperEq4 e = paper_eq4(finger, q.data() + 2, T);
        Hand hh = h;
        if (routing)
          for (int k = 0; k < e.n; ++k)
            hh.fingers[static_cast<size_t>(f)]
                .phalanges[static_cast<size_t>(k)]
                .tendon_moment_arm_m = e.moment_arm[k];
        const Finger& model = hh.fingers[static_cast<size_t>(f)];
        const FingerChain c = make_finger_chain(hh, f);
        const FingerStatics s = finger_statics(model, c, q.data(), finger_pose(c, q.data()), T);
        for (int k = 0; k < e.n; ++k) {
          const bool a = s.contact_force[k] > 1e-6, b = e.force[k] > 1e-6;
          ++rows;
          same += a == b;
          if (k == e.n - 1) {
            ++distal;
            distal_same += a == b;
          }
          diff.push_back(std::abs(s.contact_force[k] - e.force[k]));
        }
      }
    std::sort(diff.begin(), diff.end());
    agree = 100.0 * double(same) / double(rows);
    agree_distal = 100.0 * double(distal_same) / double(distal);
    median = diff[diff.size() / 2];
    p90 = diff[diff.size() * 9 / 10];
  }
  state.counters["agree_all_pct"] = agree;
  state.counters["agree_distal_pct"] = agree_distal;
  state.counters["diff_median_N"] = median;
  state.counters["diff_p90_N"] = p90;
}
BENCHMARK(paper_eq4_vs_virtual_work)->ArgName("arms")->Arg(0)->Arg(1)->Iterations(1);

BENCHMARK_MAIN();
