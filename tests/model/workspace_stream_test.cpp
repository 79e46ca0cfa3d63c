// A workspace block longer than `stream_block` is drawn and reduced piece by piece (issue 19,
// limits). Oracle: the same run held whole — the hull of the pieces' extreme points is the hull
// of all samples, so hull volumes agree to Qhull's rounding and voxel sets, bounds and samples
// exactly — on the default hand and variants, in every state (the fixed state's flat fingers go
// through the planar hull); and a child process's peak RSS, which no longer grows with the count.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <random>

#include "model/geometry/convex_hull_3d.hpp"
#include "model/geometry/planar_hull.hpp"
#include "model/hand/default_hand.hpp"
#include "model/workspace/reachable_workspace.hpp"
#include "tests/support/child_rss.hpp"
#include "tests/support/variant_hands.hpp"

using namespace foldhand::model;

namespace {

void expect_same_volume(const VolumeEstimate& a, const VolumeEstimate& b, const std::string& what) {
  auto near = [&](double x, double y, const std::string& k) {
    EXPECT_NEAR(x, y, 1e-12 * std::max(std::abs(y), 1e-12)) << what << " " << k;
  };
  near(a.hull_m3, b.hull_m3, "hull");
  EXPECT_EQ(a.voxel_m3, b.voxel_m3) << what;
  ASSERT_EQ(a.hull_replicates_m3.size(), b.hull_replicates_m3.size());
  for (size_t r = 0; r < a.hull_replicates_m3.size(); ++r) {
    near(a.hull_replicates_m3[r], b.hull_replicates_m3[r], "hull replicate " + std::to_string(r));
    EXPECT_EQ(a.voxel_replicates_m3[r], b.voxel_replicates_m3[r]) << what << " replicate " << r;
  }
}

}  // namespace

TEST(WorkspaceStream, PiecewiseBlocksGiveTheWholeBlocksWorkspace) {
  const std::vector<std::pair<std::string, Hand>> hands = {
      {"default", default_hand()},
      {"three phalanges", foldhand::testing::variant_three_phalanges()},
      {"fixed palm", foldhand::testing::variant_fixed_palm()}};
  for (const auto& [name, hand] : hands)
    for (HandState state : {HandState::kFixed, HandState::kCompliant, HandState::kFolding}) {
      if (state == HandState::kFolding && name == "fixed palm") continue;  // it does not fold
      WorkspaceOptions whole;
      whole.state = state;
      whole.samples = 1 << 14;
      whole.replicates = 2;
      whole.keep_points = state == HandState::kCompliant;  // both paths, with and without
      WorkspaceOptions pieces = whole;
      pieces.stream_block = 1500;  // 8192 per block: five pieces and a short one
      const WorkspaceResult a = reachable_workspace(hand, pieces);
      const WorkspaceResult b = reachable_workspace(hand, whole);
      const std::string what = name + " state " + std::to_string(static_cast<int>(state));
      ASSERT_EQ(a.fingers.size(), b.fingers.size());
      for (size_t f = 0; f < a.fingers.size(); ++f) {
        expect_same_volume(a.fingers[f].volume, b.fingers[f].volume,
                           what + " " + b.fingers[f].name);
        EXPECT_EQ(a.fingers[f].min_m, b.fingers[f].min_m) << what;
        EXPECT_EQ(a.fingers[f].max_m, b.fingers[f].max_m) << what;
        EXPECT_TRUE(a.fingers[f].points == b.fingers[f].points) << what;
        if (state == HandState::kFixed) {
          EXPECT_EQ(b.fingers[f].volume.hull_m3, 0.0) << what << ": a flat finger";
        }
      }
      expect_same_volume(a.hand, b.hand, what + " hand");
      EXPECT_GT(a.hand.hull_m3, 0.0) << what;
    }
}

TEST(WorkspaceStream, PlanarHullKeepsTheExtremesOfAFlatSet) {
  // A square's samples in a tilted plane: its four corners are in the set, every other point is
  // inside, so the planar hull is the corners (with rounding, perhaps a few edge points); the 3-D
  // hull with a point off the plane is the same pyramid from the corners as from all points.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  const Eigen::Vector3d o(0.01, -0.02, 0.03), ex(0.03, 0.01, 0.0), ey(-0.004, 0.012, 0.02);
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 5000; ++i) p.push_back(o + u(rng) * ex + u(rng) * ey);
  for (double a : {0.0, 1.0})
    for (double b : {0.0, 1.0}) p.push_back(o + a * ex + b * ey);
  for (int i = 0; i < 300; ++i) p.push_back(o + u(rng) * ex);  // on an edge: collinear, dropped
  const auto h = planar_hull_points(p);
  // The corners, and at most a few edge points that rounding left a hair outside the chord.
  EXPECT_GE(h.size(), 4u);
  EXPECT_LE(h.size(), 12u);
  for (double a : {0.0, 1.0})
    for (double b : {0.0, 1.0})
      EXPECT_NE(std::find(h.begin(), h.end(), Eigen::Vector3d(o + a * ex + b * ey)), h.end());
  const Eigen::Vector3d apex = o + 0.5 * ex + 0.5 * ey + 0.05 * ex.cross(ey).normalized();
  auto with_apex = [&](std::vector<Eigen::Vector3d> v) {
    v.push_back(apex);
    return convex_hull_3d(v).volume_m3;
  };
  EXPECT_NEAR(with_apex(h), with_apex(p), 1e-12 * with_apex(p));
  // Not flat: returned as it is.
  p.push_back(apex);
  EXPECT_EQ(planar_hull_points(p).size(), p.size());
  // Collinear: the two ends; one point: itself.
  const std::vector<Eigen::Vector3d> line = {o, o + ex, o + 0.5 * ex, o + 0.25 * ex};
  EXPECT_EQ(planar_hull_points(line).size(), 2u);
  EXPECT_EQ(planar_hull_points({o, o, o, o}).size(), 1u);
}

// 2^22 samples of one finger in one block, pieces of 2^16: held whole, the block alone would take
// 96 MB (24 B a sample). The child's peak RSS may grow by 40 MB at most (pieces of 1.5 MB, the
// voxel set and Qhull's working memory).
TEST(WorkspaceStream, MemoryDoesNotGrowWithTheSampleCount) {
  const Hand hand = foldhand::testing::keep_fingers(default_hand(), {"index"});
  const auto m = foldhand::testing::measure_in_child([&] {
    WorkspaceOptions o;
    o.state = HandState::kCompliant;
    o.samples = 1u << 22;
    o.replicates = 1;
    o.threads = 1;
    o.stream_block = 1u << 16;
    return reachable_workspace(hand, o).hand.hull_m3;
  });
  ASSERT_TRUE(m.ok);
  EXPECT_GT(m.value, 0.0);
  const double grown_mb = m.rss_growth_mb;
  std::printf("2^22 samples in pieces of 2^16: peak RSS grew %.1f MB (whole block: 96 MB)\n",
              grown_mb);
  EXPECT_LT(grown_mb, 40.0);
}
