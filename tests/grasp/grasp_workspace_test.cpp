// Grasping workspace, η and the Table I trends on the default hand (and "folding raises η" on the
// hand whose thumb points along the fingers, the built-in hand until 0.3).
#include <gtest/gtest.h>

#include "model/grasp/grasp_workspace.hpp"
#include "model/hand/default_hand.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/io/input_error.hpp"
#include "model/palm/palm_table.hpp"
#include "tests/support/variant_hands.hpp"

using namespace foldhand::model;
using namespace foldhand::model::grasp;

namespace {
const Hand& the_hand() {
  static const Hand h = default_hand();
  return h;
}
const PalmTable& table() {
  static const PalmTable t = palm_fold_table(the_hand(), GraspOptions().palm_table_rows);
  return t;
}
GraspResult analyse(std::vector<int> fingers, PalmMode palm, uint64_t samples = 1 << 13,
                    uint64_t seed = 1) {
  GraspConfiguration c{std::move(fingers), palm};
  GraspOptions o;
  o.samples = samples;
  o.seed = seed;
  return grasp_analysis(the_hand(), c, o, &table());
}
const Hand& along_hand() {
  static const Hand h =
      load_hand_file(std::string(FOLDHAND_SOURCE_DIR) + "/examples/hands/thumb_along_fingers.yaml");
  return h;
}
}  // namespace

TEST(GraspConfiguration, ParsesPaperNumbersAndRequiresTheThumb) {
  EXPECT_EQ(parse_finger_list("1,2,3", the_hand()), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(parse_finger_list("5,1", the_hand()), (std::vector<int>{0, 4}));
  EXPECT_THROW(parse_finger_list("2,3", the_hand()), foldhand::InputError);
  EXPECT_THROW(parse_finger_list("1,6", the_hand()), foldhand::InputError);
  EXPECT_THROW(parse_finger_list("1,x", the_hand()), foldhand::InputError);
  EXPECT_THROW(parse_finger_list("1,2,2", the_hand()), foldhand::InputError);
}

TEST(GraspWorkspace, EtaIsAFractionAndInstancesExist) {
  for (PalmMode p : {PalmMode::kAdducted, PalmMode::kFolding}) {
    const GraspResult r = analyse({0, 1, 2}, p);
    EXPECT_GT(r.instances, 0u);
    EXPECT_GT(r.eta, 0.0);
    EXPECT_LE(r.eta, 1.0);
    EXPECT_GT(r.quality.ssv.mean, 0.0);
    EXPECT_GE(r.quality.vm.mean, 0.0);
  }
}

TEST(GraspWorkspace, SameSeedSameResult) {
  const GraspResult a = analyse({0, 1, 2}, PalmMode::kFolding, 1 << 12, 3);
  const GraspResult b = analyse({0, 1, 2}, PalmMode::kFolding, 1 << 12, 3);
  EXPECT_EQ(a.instances, b.instances);
  EXPECT_EQ(a.eta, b.eta);
  EXPECT_EQ(a.quality.ssv.mean, b.quality.ssv.mean);
}

// The paper's Table I trend "folding raises η" (Sec. III.B) holds in this model for a thumb that
// points along the fingers; on the built-in hand, whose thumb opposes with the palm adducted, it
// does not (the study's Table I section gives the verdict; model/inhand/README.md, "Thumb
// opposition check", the mechanism).
TEST(GraspWorkspace, FoldingRaisesEtaInEveryPaperConfiguration) {
  const PalmTable t = palm_fold_table(along_hand(), GraspOptions().palm_table_rows);
  for (std::vector<int> c :
       std::vector<std::vector<int>>{{0, 1, 2, 3, 4}, {0, 1, 2, 3}, {0, 1, 3}, {0, 1, 2}, {0, 4}}) {
    GraspOptions o;
    o.samples = 1 << 13;
    const GraspResult u = grasp_analysis(along_hand(), {c, PalmMode::kAdducted}, o, &t);
    const GraspResult f = grasp_analysis(along_hand(), {c, PalmMode::kFolding}, o, &t);
    EXPECT_GT(f.eta, u.eta) << "configuration of " << c.size() << " fingers";
  }
}

TEST(GraspWorkspace, FiveFingersBeatThumbAndLittleInMssvAndMvm) {
  for (PalmMode p : {PalmMode::kAdducted, PalmMode::kFolding}) {
    const GraspResult five = analyse({0, 1, 2, 3, 4}, p), two = analyse({0, 4}, p);
    EXPECT_GT(five.quality.ssv.mean, two.quality.ssv.mean);
    EXPECT_GT(five.quality.vm.mean, two.quality.vm.mean);
  }
}

// V_P and V_r by the same voxel estimator (Eq. 5): every grasp point is a contact candidate, so
// every grasp voxel is a reach voxel. The reach set is counted from all candidates (not only the
// hull vertices a block keeps), so the occupied reach volume is a dense cloud's: at 2^14
// postures × ≥ 10 candidates it fills a sizeable part of its own hull.
TEST(GraspWorkspace, VoxelEstimatesCountEveryCandidate) {
  const Hand h = default_hand();
  GraspConfiguration cfg;
  cfg.fingers = parse_finger_list("1,2,3", h);
  cfg.palm = PalmMode::kAdducted;
  GraspOptions o;
  o.samples = 1 << 14;
  o.keep_points = true;
  const GraspResult r = grasp_analysis(h, cfg, o);
  ASSERT_GT(r.instances, 0u);
  EXPECT_LE(r.grasp_voxel_m3, r.reach_voxel_m3);
  EXPECT_LE(r.eta_voxel, 1.0);
  // Hull vertices alone (a few hundred per block) would occupy far less than this.
  EXPECT_GT(r.reach_voxel_m3, 0.2 * r.reach_hull_m3);
}

// voxel_estimate = false (the optimiser's setting when no metric reads eta_voxel) skips only the
// voxel keys: the hull η, its replicates, the instances and the quality means are the same
// doubles, the voxel fields 0 — on the default hand and on a three-phalanx variant, folding.
TEST(GraspWorkspace, VoxelEstimateOffChangesNothingElse) {
  for (const Hand& h : {default_hand(), foldhand::testing::variant_three_phalanges()}) {
    const GraspConfiguration cfg{{0, 1, 2}, PalmMode::kFolding};
    GraspOptions o;
    o.samples = 1 << 14;
    const GraspResult on = grasp_analysis(h, cfg, o);
    o.voxel_estimate = false;
    const GraspResult off = grasp_analysis(h, cfg, o);
    ASSERT_GT(on.instances, 0u);
    EXPECT_GT(on.eta_voxel, 0.0);
    EXPECT_EQ(off.eta_voxel, 0.0);
    EXPECT_EQ(off.reach_voxel_m3, 0.0);
    EXPECT_EQ(off.eta, on.eta);
    EXPECT_EQ(off.eta_replicates, on.eta_replicates);
    EXPECT_EQ(off.reach_hull_m3, on.reach_hull_m3);
    EXPECT_EQ(off.instances, on.instances);
    EXPECT_EQ(off.quality.ssv.mean, on.quality.ssv.mean);
    EXPECT_EQ(off.quality.vm.mean, on.quality.vm.mean);
  }
}
