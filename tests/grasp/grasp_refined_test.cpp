// The refined estimator of η (grasp_workspace.hpp, GraspEstimator::kRefined) against the plain
// one: its uniform stage is the plain estimator, so MSSV, MVM and the instances are the plain
// ones exactly; its rounds only add points of P (and, being contact candidates, of V_r); it
// converges to the same hull from below, faster.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <stdexcept>

#include "model/grasp/grasp_workspace.hpp"
#include "model/hand/default_hand.hpp"
#include "model/palm/palm_table.hpp"
#include "tests/support/variant_hands.hpp"

using namespace foldhand::model;
using namespace foldhand::model::grasp;

namespace {

std::vector<std::array<double, 3>> sorted_points(const std::vector<Eigen::Vector3d>& p) {
  std::vector<std::array<double, 3>> s;
  for (const auto& v : p) s.push_back({v.x(), v.y(), v.z()});
  std::sort(s.begin(), s.end());
  return s;
}

struct Case {
  const char* name;
  Hand hand;
  std::vector<int> fingers;
  PalmMode palm;
};

std::vector<Case> cases() {
  return {{"default 1-5 F", default_hand(), {0, 1, 2, 3, 4}, PalmMode::kFolding},
          {"default thumb+little U", default_hand(), {0, 4}, PalmMode::kAdducted},
          {"three phalanges 1-3 U",
           foldhand::testing::variant_three_phalanges(),
           {0, 1, 2},
           PalmMode::kAdducted},
          {"six fingers 1,3,6 F",
           foldhand::testing::variant_six_fingers(),
           {0, 2, 5},
           PalmMode::kFolding},
          {"fixed palm 1-3 U",
           foldhand::testing::variant_fixed_palm(),
           {0, 1, 2},
           PalmMode::kAdducted}};
}

}  // namespace

// Same uniform stage, so the same instances and quality means bit for bit; every plain grasp
// point is in the refined P; the rounds tested refine_fraction more postures and found grasps
// (the default hand's cells: 20-40 % of postures near a grasp are grasps); the hulls only grow;
// η stays a ratio of nested sets (≤ 1).
TEST(GraspRefinedEstimator, KeepsThePlainResultsAndOnlyAddsPointsOfP) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    GraspOptions o;
    o.samples = 1 << 15;
    o.keep_points = true;
    const GraspResult plain = grasp_analysis(c.hand, {c.fingers, c.palm}, o);
    o.estimator = GraspEstimator::kRefined;
    const GraspResult ref = grasp_analysis(c.hand, {c.fingers, c.palm}, o);
    ASSERT_GT(plain.instances, 0u);
    EXPECT_EQ(ref.samples, plain.samples);
    EXPECT_EQ(ref.instances, plain.instances);
    EXPECT_EQ(ref.quality.ssv.mean, plain.quality.ssv.mean);
    EXPECT_EQ(ref.quality.vm.mean, plain.quality.vm.mean);
    EXPECT_EQ(ref.quality.ssv.mean_se, plain.quality.ssv.mean_se);
    const uint64_t per_rep = o.samples / 4;
    const uint64_t per_round = (static_cast<uint64_t>(0.1 * per_rep + 0.5) + 3) / 4;
    // Every replicate that has a grasp tests per_round postures a round (4 replicates, 4 rounds).
    EXPECT_GT(ref.tested, plain.samples);
    EXPECT_LE(ref.tested, plain.samples + 4 * 4 * per_round);
    EXPECT_EQ((ref.tested - plain.samples) % per_round, 0u);
    EXPECT_GT(ref.refined_instances, 0u);
    EXPECT_LE(ref.refined_instances, ref.tested - ref.samples);
    const auto rp = sorted_points(ref.grasp_points);
    for (const auto& p : sorted_points(plain.grasp_points))
      ASSERT_TRUE(std::binary_search(rp.begin(), rp.end(), p));
    EXPECT_GT(ref.grasp_points.size(), plain.grasp_points.size());
    EXPECT_GE(ref.grasp_hull_m3, plain.grasp_hull_m3 * (1 - 1e-12));
    EXPECT_GE(ref.reach_hull_m3, plain.reach_hull_m3 * (1 - 1e-12));
    EXPECT_GE(ref.grasp_voxel_m3, plain.grasp_voxel_m3);
    EXPECT_LE(ref.eta, 1.0);
    EXPECT_LE(ref.eta_voxel, 1.0);
    for (double e : ref.eta_replicates) EXPECT_LE(e, 1.0);
  }
}

// Rounds draw from streams fixed by (seed, replicate, round) and their seeds come from finished
// rounds only, so the thread count changes nothing.
TEST(GraspRefinedEstimator, IndependentOfTheThreadCount) {
  GraspOptions o;
  o.samples = 1 << 14;
  o.estimator = GraspEstimator::kRefined;
  const Hand hand = default_hand();
  o.threads = 1;
  const GraspResult a = grasp_analysis(hand, {{0, 1, 2}, PalmMode::kFolding}, o);
  o.threads = 2;
  const GraspResult b = grasp_analysis(hand, {{0, 1, 2}, PalmMode::kFolding}, o);
  EXPECT_EQ(a.eta, b.eta);
  EXPECT_EQ(a.eta_replicates, b.eta_replicates);
  EXPECT_EQ(a.grasp_hull_m3, b.grasp_hull_m3);
  EXPECT_EQ(a.refined_instances, b.refined_instances);
  EXPECT_EQ(a.tested, b.tested);
}

// Both estimators are lower bounds of the same hull ratio (every point of P passed the full
// grasp test), the plain one converging slowly: on the default hand's (thumb, little) F cell
// the refined η at 2^15 postures is closer to the plain one at 16× the postures than the plain
// one at 2^15 is, and it does not exceed the refined one at 8× its postures by more than three
// of their combined standard errors (it would if the rounds added points outside P).
TEST(GraspRefinedEstimator, ConvergesToThePlainLimitFromBelowFaster) {
  const Hand hand = default_hand();
  const PalmTable table = palm_fold_table(hand, 65);
  const GraspConfiguration cfg{{0, 4}, PalmMode::kFolding};
  GraspOptions o;
  o.samples = 1 << 15;
  const GraspResult plain_small = grasp_analysis(hand, cfg, o, &table);
  o.samples = 1 << 19;
  const GraspResult plain_large = grasp_analysis(hand, cfg, o, &table);
  o.estimator = GraspEstimator::kRefined;
  o.samples = 1 << 15;
  const GraspResult ref_small = grasp_analysis(hand, cfg, o, &table);
  o.samples = 1 << 18;
  const GraspResult ref_large = grasp_analysis(hand, cfg, o, &table);
  EXPECT_GT(plain_large.eta, plain_small.eta);  // the plain estimate is still rising
  EXPECT_LT(std::abs(ref_small.eta - plain_large.eta), std::abs(plain_small.eta - plain_large.eta))
      << "refined 2^15 " << ref_small.eta << ", plain 2^15 " << plain_small.eta << ", plain 2^19 "
      << plain_large.eta;
  EXPECT_LE(ref_small.eta, ref_large.eta + 3 * std::hypot(ref_small.eta_se, ref_large.eta_se));
}

TEST(GraspRefinedEstimator, RejectsBadOptions) {
  GraspOptions o;
  o.samples = 1024;
  o.estimator = GraspEstimator::kRefined;
  o.refine_rounds = 0;
  EXPECT_THROW(grasp_analysis(default_hand(), {{0, 1}, PalmMode::kAdducted}, o),
               std::invalid_argument);
  o.refine_rounds = 4;
  o.refine_half_width = 0;
  EXPECT_THROW(grasp_analysis(default_hand(), {{0, 1}, PalmMode::kAdducted}, o),
               std::invalid_argument);
  EXPECT_EQ(parse_grasp_estimator("refined"), GraspEstimator::kRefined);
  EXPECT_STREQ(grasp_estimator_name(GraspEstimator::kRefined), "refined");
}
