// The certified pre-filter before the wrench balance (wrench_dual_bound, grasp_feasibility.hpp)
// and the adaptive estimator (grasp_workspace.hpp), checked against the full test and the plain
// estimator.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "model/geometry/voxel_volume.hpp"
#include "model/grasp/grasp_feasibility.hpp"
#include "model/grasp/grasp_workspace.hpp"
#include "model/grasp/radix_voxel_keys.hpp"
#include "model/hand/default_hand.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/palm/palm_folds.hpp"
#include "tests/support/variant_hands.hpp"

using namespace foldhand::model;
using namespace foldhand::model::grasp;

namespace {

// Random wrench problems built to straddle feasibility: contacts on a sphere of radius ρ about the
// origin with normals towards it tilted by up to `tilt`, forces 0.2–3 N, two or three "fingers"
// whose bases carry torques a fraction of their contacts' moment.
struct Problem {
  std::vector<LoadedContact> contacts;
  std::vector<BaseJoint> bases;
  Eigen::Vector3d center;
};

Problem random_problem(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1, 1), P(0, 1);
  Problem p;
  const int fingers = 2 + static_cast<int>(P(rng) * 2.99);
  const double rho = 0.02 + 0.03 * P(rng), tilt = 0.8 * P(rng);
  for (int f = 0; f < fingers; ++f) {
    BaseJoint b;
    b.point_m = Eigen::Vector3d(U(rng), U(rng), U(rng)) * 0.05;
    b.axis = Eigen::Vector3d(U(rng), U(rng), U(rng)).normalized();
    p.bases.push_back(b);
    const int n = 1 + static_cast<int>(P(rng) * 2.99);
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d dir = Eigen::Vector3d(U(rng), U(rng), U(rng)).normalized();
      const Eigen::Vector3d jitter = Eigen::Vector3d(U(rng), U(rng), U(rng)) * tilt;
      p.contacts.push_back({rho * dir, (-dir + jitter).normalized(), 0.2 + 2.8 * P(rng), f});
    }
  }
  // Base torques: a random fraction of what the normal forces exert about each base axis, so the
  // base rows are sometimes within the friction range and sometimes not.
  for (int f = 0; f < fingers; ++f) {
    double m = 0;
    for (const auto& c : p.contacts)
      if (c.finger == f)
        m += p.bases[f].axis.dot(
            (c.position_m - p.bases[f].point_m).cross(c.normal_force_n * c.normal));
    p.bases[f].torque_nm = m * (1 + 0.3 * U(rng));
  }
  p.center = Eigen::Vector3d::Zero();
  for (const auto& c : p.contacts) p.center += c.position_m;
  p.center /= static_cast<double>(p.contacts.size());
  return p;
}

}  // namespace

// Soundness: a posture the full test accepts is never rejected by the dual bound, and the bound is
// useful (it rejects many infeasible ones).
TEST(GraspPrefilter, NeverRejectsWhatTheBalanceAccepts) {
  std::mt19937_64 rng(18);
  FeasibilityOptions o;
  o.friction_mu = 0.8;
  o.stop_when_certified_infeasible = true;
  int feasible = 0, infeasible = 0, rejected = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const Problem p = random_problem(rng);
    double total = 0;
    for (const auto& c : p.contacts) total += c.normal_force_n;
    const bool reject =
        wrench_dual_bound(p.contacts, p.bases, p.center, o) > o.tolerance * total * (1 + 1e-9);
    FeasibilityOptions full = o;
    full.stop_when_certified_infeasible = false;
    full.max_iterations = 4000;
    const bool ok = wrench_balance(p.contacts, p.bases, p.center, full).feasible;
    if (ok) {
      ++feasible;
      EXPECT_FALSE(reject) << "trial " << trial;
    } else {
      ++infeasible;
      rejected += reject;
    }
  }
  EXPECT_GT(feasible, 500);             // the problems straddle feasibility
  EXPECT_GT(rejected, infeasible / 2);  // and the filter does reject most infeasible ones
}

// The real pipeline: every posture the pre-filter rejects is re-checked by wrench_balance (audit),
// on the default hand and on variant hands, adducted and folding; and the results are those of
// the run without the pre-filter, bit for bit.
TEST(GraspPrefilter, WorkspaceResultsUnchangedAndNoFalseRejections) {
  struct Case {
    Hand hand;
    std::vector<int> fingers;
  };
  std::vector<Case> cases = {{default_hand(), {0, 1, 2, 3, 4}},
                             {default_hand(), {0, 4}},
                             {foldhand::testing::variant_three_phalanges(), {0, 1, 2}},
                             {foldhand::testing::variant_six_fingers(), {0, 1, 2, 3, 4, 5}},
                             {foldhand::testing::variant_three_fingers(), {0, 1, 2}}};
  uint64_t rejected = 0;
  for (const auto& c : cases)
    for (PalmMode pm : {PalmMode::kAdducted, PalmMode::kFolding}) {
      if (pm == PalmMode::kFolding && !palm_folds(c.hand)) continue;
      GraspOptions o;
      o.samples = 1 << 14;
      o.audit_prefilter = true;
      const GraspResult with = grasp_analysis(c.hand, {c.fingers, pm}, o);
      GraspOptions off = o;
      off.prefilter_iterations = -1;
      const GraspResult without = grasp_analysis(c.hand, {c.fingers, pm}, off);
      EXPECT_EQ(with.prefilter_false_rejections, 0u);
      EXPECT_EQ(with.instances, without.instances);
      EXPECT_EQ(with.eta, without.eta);
      EXPECT_EQ(with.quality.ssv.mean, without.quality.ssv.mean);
      EXPECT_EQ(with.quality.vm.mean, without.quality.vm.mean);
      EXPECT_EQ(without.prefilter_rejected, 0u);
      rejected += with.prefilter_rejected;
    }
  EXPECT_GT(rejected, 10000u);  // the filter did real work
}

// The adaptive estimator (opt-in) against the plain one at large N: MSSV and MVM are
// self-normalised importance-sampling means of the same conditional expectation, so they agree
// within three combined standard errors; every instance it counts passed the same full test.
// Its η is not asserted against the plain one: it tests only an eighth of the uniform postures,
// so it can miss grasp regions the plain run finds (seen here: 0.342 vs 0.399), see
// grasp_workspace.hpp.
TEST(GraspAdaptiveEstimator, AgreesWithPlainAtLargeN) {
  struct Case {
    Hand hand;
    std::vector<int> fingers;
    PalmMode palm;
  };
  // Grasps are rare (≈ 1 % of postures) on the hand whose thumb points along the fingers (the
  // built-in hand until 0.3), where the estimator pays; the built-in thumb opposes and grasps
  // are common.
  const Hand along =
      load_hand_file(std::string(FOLDHAND_SOURCE_DIR) + "/examples/hands/thumb_along_fingers.yaml");
  Hand three_phalanges_along = foldhand::testing::variant_three_phalanges();
  three_phalanges_along.fingers[0].mount = along.fingers[0].mount;
  const std::vector<Case> cases = {{along, {0, 1, 2}, PalmMode::kFolding},
                                   {along, {0, 4}, PalmMode::kFolding},
                                   {three_phalanges_along, {0, 1, 2}, PalmMode::kAdducted}};
  for (const auto& c : cases) {
    GraspOptions o;
    o.samples = 1 << 17;
    o.replicates = 8;
    const GraspResult plain = grasp_analysis(c.hand, {c.fingers, c.palm}, o);
    o.estimator = GraspEstimator::kAdaptive;
    const GraspResult ad = grasp_analysis(c.hand, {c.fingers, c.palm}, o);
    ASSERT_GT(plain.instances, 50u);
    ASSERT_GT(ad.instances, plain.instances);
    EXPECT_LE(ad.instances, ad.tested);
    EXPECT_LT(ad.tested, plain.tested);
    const auto close = [](const Summary& a, const Summary& b) {
      return std::abs(a.mean - b.mean) <= 3 * std::hypot(a.mean_se, b.mean_se);
    };
    EXPECT_TRUE(close(ad.quality.ssv, plain.quality.ssv))
        << ad.quality.ssv.mean << " ± " << ad.quality.ssv.mean_se << " vs "
        << plain.quality.ssv.mean << " ± " << plain.quality.ssv.mean_se;
    EXPECT_TRUE(close(ad.quality.vm, plain.quality.vm))
        << ad.quality.vm.mean << " ± " << ad.quality.vm.mean_se << " vs " << plain.quality.vm.mean
        << " ± " << plain.quality.vm.mean_se;
    EXPECT_GT(ad.eta, 0.0);
    EXPECT_LE(ad.eta, 1.0);
  }
}

// The radix-sorted voxel keys of the workspace blocks equal voxel_keys' (std::sort) on clouds of
// the sizes and spreads a block has, including negative coordinates and exact cell boundaries.
TEST(GraspVoxelKeys, RadixEqualsSortedKeys) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const double spread = trial % 2 ? 0.15 : 3e-3;
    std::uniform_real_distribution<double> U(-spread, spread);
    std::vector<Eigen::Vector3d> p(static_cast<size_t>(1 + trial * 700));
    for (auto& x : p) x = Eigen::Vector3d(U(rng), U(rng), U(rng)) + Eigen::Vector3d(0.01, -0.05, 0);
    p.front() = Eigen::Vector3d(0.004, -0.002, 0);  // on cell boundaries at h = 2 mm
    EXPECT_EQ(radix_voxel_keys(p, 2e-3), voxel_keys(p, 2e-3)) << "trial " << trial;
  }
}

// The reach pilot filter (grasp_workspace.cpp, uniform_blocks): the candidates of a replicate's
// later blocks certified inside the hull of block 0's go before Qhull. V_r's hull must be the
// one Qhull gives on every block's candidates, on the default and variant hands, adducted and
// folding, with 4 blocks per replicate; instances, voxels and qualities are untouched.
TEST(GraspReachFilter, SameHullsAsQhullOnEveryCandidate) {
  struct Case {
    Hand hand;
    std::vector<int> fingers;
  };
  const std::vector<Case> cases = {{default_hand(), {0, 1, 2, 3, 4}},
                                   {default_hand(), {0, 1}},
                                   {foldhand::testing::variant_three_phalanges(), {0, 1, 2}},
                                   {foldhand::testing::variant_six_fingers(), {0, 2, 5}}};
  for (const auto& c : cases)
    for (PalmMode pm : {PalmMode::kAdducted, PalmMode::kFolding}) {
      if (pm == PalmMode::kFolding && !palm_folds(c.hand)) continue;
      GraspOptions o;
      o.samples = 1 << 15;  // 4 replicates of 4 blocks
      GraspOptions off = o;
      off.reach_pilot_filter = false;
      const GraspResult with = grasp_analysis(c.hand, {c.fingers, pm}, o);
      const GraspResult without = grasp_analysis(c.hand, {c.fingers, pm}, off);
      ASSERT_GT(without.reach_hull_m3, 0);
      EXPECT_NEAR(with.reach_hull_m3, without.reach_hull_m3, 1e-12 * without.reach_hull_m3);
      EXPECT_NEAR(with.grasp_hull_m3, without.grasp_hull_m3, 1e-12 * without.reach_hull_m3);
      EXPECT_NEAR(with.eta, without.eta, 1e-12);
      ASSERT_EQ(with.eta_replicates.size(), without.eta_replicates.size());
      for (size_t r = 0; r < with.eta_replicates.size(); ++r)
        EXPECT_NEAR(with.eta_replicates[r], without.eta_replicates[r], 1e-12) << "replicate " << r;
      EXPECT_EQ(with.instances, without.instances);
      EXPECT_EQ(with.reach_voxel_m3, without.reach_voxel_m3);
      EXPECT_EQ(with.quality.ssv.mean, without.quality.ssv.mean);
    }
}
