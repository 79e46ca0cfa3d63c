// The fingertip and its 3 × n Jacobian beside Orocos KDL, the kinematics library of ROS (issue 18,
// aim 2: "add the Pinocchio/KDL comparison to bench/ if it can be built from Debian packages";
// KDL is Debian's liborocos-kdl-dev, Pinocchio is not packaged for Debian 12). The same chains
// (the built-in hand's thumb and index, FingerChain: Rz(−side·φ), the mount, the compliant base
// about its axis, flexion about +x with phalanges along +y) and the same postures as
// bench_model's chain_double / chain_analytic, in one program and one run. Before timing, every
// posture's KDL position and translational Jacobian rows are compared with foldhand's; a
// difference above 1e-12 m (or m/rad) ends the benchmark with an error instead of a figure.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <string>
#include <vector>

#include "bench/chain_postures.hpp"
#include "model/hand/default_hand.hpp"
#include "model/kinematics/analytic_jacobian.hpp"
#include "model/kinematics/finger_chain.hpp"
#include "model/kinematics/forward_kinematics.hpp"

using namespace foldhand::model;

namespace {

constexpr int kN = 1024;

// FingerChain as a KDL chain: each segment's joint turns its frame, then the segment's tip frame
// follows (KDL: T_k = T_{k−1} · joint_k(q_k) · tip_k).
KDL::Chain kdl_chain(const FingerChain& c) {
  KDL::Chain ch;
  const Eigen::Matrix3d& M = c.mount_rotation;
  const KDL::Rotation mount(M(0, 0), M(0, 1), M(0, 2), M(1, 0), M(1, 1), M(1, 2), M(2, 0), M(2, 1),
                            M(2, 2));
  const KDL::Vector m(c.mount_position.x(), c.mount_position.y(), c.mount_position.z());
  // Rz(−side·φ): a joint about z scaled by −side (0 for the middle's frame, which does not turn).
  ch.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ, -static_cast<double>(c.side)),
                             KDL::Frame(mount, m)));
  const KDL::Vector axis(c.base_axis.x(), c.base_axis.y(), c.base_axis.z());
  ch.addSegment(KDL::Segment(KDL::Joint(KDL::Vector::Zero(), axis, KDL::Joint::RotAxis)));
  for (int k = 0; k < c.n; ++k)
    ch.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotX),
                               KDL::Frame(KDL::Vector(0, c.length[static_cast<size_t>(k)], 0))));
  return ch;
}

struct Case {
  FingerChain chain;
  KDL::Chain kdl;
  std::vector<KDL::JntArray> q_kdl;
  std::vector<double> q;
  double worst_position = 0, worst_jacobian = 0;
};

Case make_case(const char* finger) {
  const Hand h = default_hand();
  Case k{make_finger_chain(h, h.finger_index(finger)), {}, {}, foldhand::bench::chain_postures(kN)};
  k.kdl = kdl_chain(k.chain);
  const int dofs = k.chain.dofs();
  KDL::ChainFkSolverPos_recursive fk(k.kdl);
  KDL::ChainJntToJacSolver jac(k.kdl);
  KDL::Frame f;
  KDL::Jacobian J(k.kdl.getNrOfJoints());
  for (int i = 0; i < kN; ++i) {
    const double* qi = &k.q[static_cast<size_t>(i * kMaxDofs)];
    KDL::JntArray a(k.kdl.getNrOfJoints());
    for (int j = 0; j < dofs; ++j) a(j) = qi[j];
    fk.JntToCart(a, f);
    jac.JntToJac(a, J);
    const Eigen::Vector3d p = fingertip_position(k.chain, qi);
    const PointJacobian Ja = fingertip_jacobian_analytic(k.chain, qi);
    for (int r = 0; r < 3; ++r) {
      k.worst_position = std::max(k.worst_position, std::abs(f.p(r) - p[r]));
      for (int j = 0; j < dofs; ++j)
        k.worst_jacobian = std::max(k.worst_jacobian, std::abs(J(r, j) - Ja(r, j)));
    }
    k.q_kdl.push_back(a);
  }
  return k;
}

bool agrees(benchmark::State& state, const Case& k) {
  if (k.worst_position <= 1e-12 && k.worst_jacobian <= 1e-12) return true;
  state.SkipWithError(("KDL and foldhand differ: position " + std::to_string(k.worst_position) +
                       ", Jacobian " + std::to_string(k.worst_jacobian))
                          .c_str());
  return false;
}

void kdl_position(benchmark::State& state, const char* finger) {
  const Case k = make_case(finger);
  if (!agrees(state, k)) return;
  KDL::ChainFkSolverPos_recursive fk(k.kdl);
  KDL::Frame f;
  for (auto _ : state)
    for (const KDL::JntArray& a : k.q_kdl) {
      fk.JntToCart(a, f);
      benchmark::DoNotOptimize(f.p.data);
    }
  state.SetItemsProcessed(state.iterations() * kN);
}

void kdl_jacobian(benchmark::State& state, const char* finger) {
  const Case k = make_case(finger);
  if (!agrees(state, k)) return;
  KDL::ChainJntToJacSolver jac(k.kdl);
  KDL::Jacobian J(k.kdl.getNrOfJoints());
  for (auto _ : state)
    for (const KDL::JntArray& a : k.q_kdl) {
      jac.JntToJac(a, J);
      benchmark::DoNotOptimize(J.data.data());
    }
  state.SetItemsProcessed(state.iterations() * kN);
}

// foldhand on the same chains and postures, in the same run.
void foldhand_position(benchmark::State& state, const char* finger) {
  const Case k = make_case(finger);
  if (!agrees(state, k)) return;
  for (auto _ : state)
    for (int i = 0; i < kN; ++i)
      benchmark::DoNotOptimize(
          fingertip_position(k.chain, &k.q[static_cast<size_t>(i * kMaxDofs)]));
  state.SetItemsProcessed(state.iterations() * kN);
}

void foldhand_jacobian(benchmark::State& state, const char* finger) {
  const Case k = make_case(finger);
  if (!agrees(state, k)) return;
  for (auto _ : state)
    for (int i = 0; i < kN; ++i)
      benchmark::DoNotOptimize(
          fingertip_jacobian_analytic(k.chain, &k.q[static_cast<size_t>(i * kMaxDofs)]));
  state.SetItemsProcessed(state.iterations() * kN);
}

}  // namespace

BENCHMARK_CAPTURE(kdl_position, index, "index");
BENCHMARK_CAPTURE(foldhand_position, index, "index");
BENCHMARK_CAPTURE(kdl_position, thumb, "thumb");
BENCHMARK_CAPTURE(foldhand_position, thumb, "thumb");
BENCHMARK_CAPTURE(kdl_jacobian, index, "index");
BENCHMARK_CAPTURE(foldhand_jacobian, index, "index");
BENCHMARK_CAPTURE(kdl_jacobian, thumb, "thumb");
BENCHMARK_CAPTURE(foldhand_jacobian, thumb, "thumb");
BENCHMARK_MAIN();
