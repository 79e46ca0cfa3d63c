// Model benchmarks: chain evaluations per second (double and Jet), the Monte Carlo workspace and
// the palm equilibrium (dense SQP beside Ipopt).
#include <benchmark/benchmark.h>

#include "bench/chain_postures.hpp"
#include "model/geometry/convex_hull_3d.hpp"
#include "model/geometry/hull_prefilter.hpp"
#include "model/geometry/voxel_volume.hpp"
#include "model/hand/default_hand.hpp"
#include "model/kinematics/analytic_jacobian.hpp"
#include "model/kinematics/jacobian.hpp"
#include "model/palm/palm_equilibrium.hpp"
#include "model/palm/palm_table.hpp"
#include "model/sampling/unit_cube_sampler.hpp"
#include "model/workspace/fingertip_batch.hpp"
#include "model/workspace/posture_sampler.hpp"
#include "model/workspace/reachable_workspace.hpp"
#include "model/workspace/sincos_batch.hpp"

using namespace foldhand::model;

namespace {

void chain_double(benchmark::State& state, const char* finger) {
  const Hand h = default_hand();
  const FingerChain c = make_finger_chain(h, h.finger_index(finger));
  constexpr int kN = 4096;
  const auto q = foldhand::bench::chain_postures(kN);
  for (auto _ : state) {
    for (int i = 0; i < kN; ++i) benchmark::DoNotOptimize(fingertip_position(c, &q[i * kMaxDofs]));
  }
  state.SetItemsProcessed(state.iterations() * kN);
}

// The workspace's batched fingertips (AVX2 + libmvec where the CPU has them) on the same postures
// as chain_double.
void chain_batch(benchmark::State& state, const char* finger) {
  const Hand h = default_hand();
  const FingerChain c = make_finger_chain(h, h.finger_index(finger));
  constexpr int kN = 4096;
  static_assert(kPostureStride == kMaxDofs);
  const auto q = foldhand::bench::chain_postures(kN);
  std::vector<Eigen::Vector3d> out(kN);
  for (auto _ : state) {
    fingertip_positions(c, q.data(), kN, out.data());
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * kN);
  state.SetLabel(fingertip_batch_vectorised() ? "avx2+libmvec" : "scalar");
}

void chain_pose_double(benchmark::State& state, const char* finger) {
  const Hand h = default_hand();
  const FingerChain c = make_finger_chain(h, h.finger_index(finger));
  constexpr int kN = 1024;
  const auto q = foldhand::bench::chain_postures(kN);
  for (auto _ : state) {
    for (int i = 0; i < kN; ++i) benchmark::DoNotOptimize(finger_pose(c, &q[i * kMaxDofs]));
  }
  state.SetItemsProcessed(state.iterations() * kN);
}

// The grasp analysis's posing path: the same postures as chain_pose_double, their pose angles'
// sin/cos in one sincos_batch call per 32 postures, then finger_pose_from_trig.
void chain_pose_batch(benchmark::State& state, const char* finger) {
  const Hand h = default_hand();
  const FingerChain c = make_finger_chain(h, h.finger_index(finger));
  constexpr int kN = 1024, kBatch = 32;
  const auto q = foldhand::bench::chain_postures(kN);
  std::vector<double> a(kBatch * kPoseAngles, 0.0), s(a.size()), co(a.size());
  for (auto _ : state) {
    for (int i0 = 0; i0 < kN; i0 += kBatch) {
      for (int j = 0; j < kBatch; ++j)
        finger_pose_angles(c, &q[static_cast<size_t>((i0 + j) * kMaxDofs)], &a[j * kPoseAngles]);
      sincos_batch(a.data(), a.size(), s.data(), co.data());
      for (int j = 0; j < kBatch; ++j)
        benchmark::DoNotOptimize(
            finger_pose_from_trig(c, &co[j * kPoseAngles], &s[j * kPoseAngles]));
    }
  }
  state.SetItemsProcessed(state.iterations() * kN);
  state.SetLabel(sincos_batch_vectorised() ? "avx2+libmvec" : "scalar");
}

void chain_jet(benchmark::State& state, const char* finger) {
  const Hand h = default_hand();
  const FingerChain c = make_finger_chain(h, h.finger_index(finger));
  constexpr int kN = 1024;
  const auto q = foldhand::bench::chain_postures(kN);
  for (auto _ : state) {
    for (int i = 0; i < kN; ++i) benchmark::DoNotOptimize(fingertip_jacobian(c, &q[i * kMaxDofs]));
  }
  state.SetItemsProcessed(state.iterations() * kN);
}

// The closed-form Jacobian (analytic_jacobian.hpp) on the same postures as chain_jet.
void chain_analytic(benchmark::State& state, const char* finger) {
  const Hand h = default_hand();
  const FingerChain c = make_finger_chain(h, h.finger_index(finger));
  constexpr int kN = 1024;
  const auto q = foldhand::bench::chain_postures(kN);
  for (auto _ : state) {
    for (int i = 0; i < kN; ++i)
      benchmark::DoNotOptimize(fingertip_jacobian_analytic(c, &q[i * kMaxDofs]));
  }
  state.SetItemsProcessed(state.iterations() * kN);
}

void workspace_samples(benchmark::State& state) {
  const Hand h = default_hand();
  WorkspaceOptions o;
  o.state = HandState::kFolding;
  o.samples = static_cast<uint64_t>(state.range(0));
  o.threads = static_cast<int>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(reachable_workspace(h, o).hand.hull_m3);
  state.SetItemsProcessed(state.iterations() * state.range(0) *
                          static_cast<int64_t>(h.fingers.size()));
}

// The work bench/workspace_numpy.py times beside NumPy/SciPy (issue 18 aim 1): compliant, random
// sampler, 4 replicates, samples per finger × threads; no fold table, no process start-up.
void workspace_compliant(benchmark::State& state) {
  const Hand h = default_hand();
  WorkspaceOptions o;
  o.state = HandState::kCompliant;
  o.sampler = SamplerKind::kRandom;
  o.samples = static_cast<uint64_t>(state.range(0));
  o.threads = static_cast<int>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(reachable_workspace(h, o).hand.hull_m3);
  state.SetItemsProcessed(state.iterations() * state.range(0) *
                          static_cast<int64_t>(h.fingers.size()));
}

// The compliant workspace's postures of chain c (palm closed), as reachable_workspace draws them.
PostureSampler compliant_postures(const Hand& h, const FingerChain& c) {
  return {&c, HandState::kCompliant, nullptr,
          closed_palm(make_palm_geometry(h)).frame_angles[static_cast<size_t>(c.frame)]};
}

// One workspace block's hull: range(0) compliant index fingertips, uniform postures; range(1) 0 =
// Qhull on every point, 1 = hull_candidates (model/geometry/hull_prefilter.hpp) then Qhull, 2 =
// this project's Quickhull (model/geometry/quickhull.hpp) on every point, 3 = the filter's first
// stage then that Quickhull, 4 = hull_candidates then that Quickhull (convex_hull_3d, what the
// workspace runs). The same polytope each way (tests/model/hull_prefilter_test.cpp,
// quickhull_test.cpp).
void block_hull(benchmark::State& state) {
  const Hand h = default_hand();
  const FingerChain c = make_finger_chain(h, h.finger_index("index"));
  const PostureSampler ps = compliant_postures(h, c);
  // Scrambled Sobol' postures in index order, as the workspace draws them (an i.i.d. sample
  // hid that every 8th Sobol' point spans an eighth of the first joint's range).
  const UnitCubeSampler sampler(SamplerKind::kSobol, ps.dims(), 1, 0);
  std::vector<Eigen::Vector3d> pts(static_cast<size_t>(state.range(0)));
  std::vector<double> u(pts.size() * static_cast<size_t>(ps.dims()));
  sampler.fill(0, pts.size(), u.data());
  double q[kMaxDofs];
  for (size_t i = 0; i < pts.size(); ++i) {
    ps.posture(&u[i * static_cast<size_t>(ps.dims())], q);
    pts[i] = fingertip_position(c, q);
  }
  const int64_t how = state.range(1);
  for (auto _ : state) {
    const ConvexHull3 hull = how == 0   ? qhull_hull_3d(pts)
                             : how == 1 ? qhull_hull_3d(hull_candidates(pts))
                             : how == 2 ? convex_hull_3d(pts)
                             : how == 3 ? convex_hull_3d(coarse_hull_candidates(pts))
                                        : convex_hull_3d(hull_candidates(pts));
    benchmark::DoNotOptimize(hull.volume_m3);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  // How much of the block each hull sees (the filters' point of existence).
  state.counters["candidates"] =
      static_cast<double>(how == 3               ? coarse_hull_candidates(pts).size()
                          : how == 1 || how == 4 ? hull_candidates(pts).size()
                                                 : pts.size());
  state.counters["vertices"] = static_cast<double>(convex_hull_3d(pts).vertices.size());
}

// What two cores give on this machine, for issue 18's "two threads ≥ 1.8× one": each thread
// runs its own copy of the work, at once (->Threads(2), real time), so the speed-up of two
// threads is 2 × (time at 1 thread) / (time at 2 threads). `vector_fma`: eight independent AVX
// multiply-adds per step, throughput-bound, no memory (the ceiling for vectorised code;
// a latency-bound loop would hide a shared core). `workspace_block`: one block of the workspace
// (index finger, 2^16 Sobol' postures: sampler, fingertips, hull filter, Quickhull, voxel keys),
// as reachable_workspace draws it, with its own buffers per thread; the argument runs its first
// stages only (0: sampling and fingertips … 3: all).
void two_cores_vector_fma(benchmark::State& state) {
  using Double4 = double __attribute__((vector_size(32)));
  Double4 a[8];
  for (int k = 0; k < 8; ++k) a[k] = Double4{1.0 + k, 2, 3, 4};
  const Double4 m = Double4{} + 1.0000001, c = Double4{} + 1e-9;
  for (auto _ : state) {
    for (int i = 0; i < 1 << 20; ++i)
      for (int k = 0; k < 8; ++k) a[k] = a[k] * m + c;
    benchmark::DoNotOptimize(a);
  }
}

void two_cores_workspace_block(benchmark::State& state) {
  const Hand h = default_hand();
  const FingerChain c = make_finger_chain(h, h.finger_index("index"));
  const PostureSampler ps = compliant_postures(h, c);
  const UnitCubeSampler sampler(SamplerKind::kSobol, ps.dims(), 1,
                                static_cast<uint64_t>(state.thread_index()));
  constexpr size_t kN = size_t(1) << 16, kChunk = 4096;
  std::vector<Eigen::Vector3d> pts(kN), kept;
  std::vector<double> u(kChunk * static_cast<size_t>(ps.dims())), q(kChunk * kPostureStride);
  const int stages = static_cast<int>(state.range(0));  // the block's first stages only: which
                                                        // of them scale worse than the FMA
  for (auto _ : state) {
    for (size_t start = 0; start < kN; start += kChunk) {
      sampler.fill(start, kChunk, u.data());
      for (size_t i = 0; i < kChunk; ++i)
        ps.posture(&u[i * static_cast<size_t>(ps.dims())], &q[i * kPostureStride]);
      fingertip_positions(c, q.data(), kChunk, &pts[start]);
    }
    if (stages >= 1) hull_candidates(pts, kept);
    if (stages >= 2) benchmark::DoNotOptimize(convex_hull_3d(kept).volume_m3);
    if (stages >= 3) benchmark::DoNotOptimize(voxel_keys(pts, 2e-3).size());
  }
  static const char* const kLabels[] = {"sample + fingertips", "+ hull filter", "+ Quickhull",
                                        "+ voxel keys (the whole block)"};
  state.SetLabel(kLabels[stages]);
}

// One cold equilibrium (mid-travel start) at half the release: the dense SQP (the default) and
// Ipopt at its pre-issue-18 tolerance, the same problem in one run.
void palm_equilibrium(benchmark::State& state) {
  const PalmGeometry g = make_palm_geometry(default_hand());
  const double s = 0.5 * full_release(g);
  for (auto _ : state) benchmark::DoNotOptimize(solve_palm_equilibrium(g, s).energy_j);
}

void palm_equilibrium_ipopt(benchmark::State& state) {
  const PalmGeometry g = make_palm_geometry(default_hand());
  const double s = 0.5 * full_release(g);
  for (auto _ : state) benchmark::DoNotOptimize(solve_palm_equilibrium_ipopt(g, s).energy_j);
}

// The 65-row fold table (what `study paper` and the folding workspace build): palm_fold_table
// (dense SQP, warm-started along the rows) and the same rows solved by Ipopt, warm-started alike.
void palm_table_65(benchmark::State& state) {
  const Hand h = default_hand();
  for (auto _ : state) benchmark::DoNotOptimize(palm_fold_table(h, 65).rows.back().servo_torque_nm);
}

void palm_table_65_ipopt(benchmark::State& state) {
  const Hand h = default_hand();
  const PalmTable grid = palm_fold_table(h, 65);
  const PalmGeometry g = make_palm_geometry(h);
  for (auto _ : state) {
    PalmState warm = closed_palm(g);
    double torque = 0;
    for (const auto& row : grid.rows) {
      const PalmEquilibrium eq = solve_palm_equilibrium_ipopt(g, row.tendon_release_m, &warm);
      warm = eq.state;
      torque += eq.servo_torque_nm;
    }
    benchmark::DoNotOptimize(torque);
  }
}

}  // namespace

BENCHMARK_CAPTURE(chain_double, thumb_tip, "thumb");
BENCHMARK_CAPTURE(chain_double, index_tip, "index");
BENCHMARK_CAPTURE(chain_batch, thumb_tip, "thumb");
BENCHMARK_CAPTURE(chain_batch, index_tip, "index");
BENCHMARK_CAPTURE(chain_pose_double, thumb_full_pose, "thumb");
BENCHMARK_CAPTURE(chain_pose_batch, thumb_full_pose, "thumb");
BENCHMARK_CAPTURE(chain_jet, thumb_tip_jacobian, "thumb");
BENCHMARK_CAPTURE(chain_jet, index_tip_jacobian, "index");
BENCHMARK_CAPTURE(chain_analytic, thumb_tip_jacobian, "thumb");
BENCHMARK_CAPTURE(chain_analytic, index_tip_jacobian, "index");
// 2^20 ≈ 10^6 samples per finger (5 fingers) and a total of 10^6 samples (2^18 per finger ≈ 1.3 M),
// on one and two threads; includes the palm fold table solve and every hull.
BENCHMARK(workspace_samples)
    ->Args({1 << 18, 1})
    ->Args({1 << 18, 2})
    ->Args({1 << 20, 2})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(workspace_compliant)
    ->Args({1 << 18, 1})
    ->Args({1 << 18, 2})
    ->Args({1 << 20, 1})
    ->Args({1 << 20, 2})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(block_hull)
    ->ArgsProduct({{1 << 15, 1 << 16, 1 << 17, 1 << 18, 1 << 20}, {0, 1, 2, 3, 4}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(two_cores_vector_fma)
    ->Threads(1)
    ->Threads(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(two_cores_workspace_block)
    ->DenseRange(0, 3)
    ->Threads(1)
    ->Threads(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(palm_equilibrium)->Unit(benchmark::kMicrosecond);
BENCHMARK(palm_equilibrium_ipopt)->Unit(benchmark::kMicrosecond);
BENCHMARK(palm_table_65)->Unit(benchmark::kMillisecond);
BENCHMARK(palm_table_65_ipopt)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
