// The interior-point filter before Quickhull (model/geometry/hull_prefilter.hpp) against Qhull on
// all points: the same volume to rounding on balls, boxes, flat sets and fingertip samples, and
// the reachable workspace's hulls against Qhull on every sample it kept.
#include <gtest/gtest.h>

#include <random>

#include "model/geometry/convex_hull_3d.hpp"
#include "model/geometry/hull_prefilter.hpp"
#include "model/hand/default_hand.hpp"
#include "model/workspace/reachable_workspace.hpp"
#include "tests/support/point_clouds.hpp"
#include "tests/support/workspace_samples.hpp"

using namespace foldhand::model;

namespace {
using foldhand::testing::Cloud;
std::vector<Eigen::Vector3d> cloud(int kind, int n, std::mt19937& rng) {
  return foldhand::testing::point_cloud(static_cast<Cloud>(kind), n, rng);  // 0..3: ball … flat
}
}  // namespace

TEST(HullPrefilter, SameHullVolumeAsQhullOnAllPoints) {
  std::mt19937 rng(4);
  for (int kind = 0; kind < 3; ++kind)
    for (int n : {300, 5000, 65536}) {
      const auto p = cloud(kind, n, rng);
      const auto kept = hull_candidates(p);
      const ConvexHull3 all = qhull_hull_3d(p), filtered = convex_hull_3d(kept);
      EXPECT_NEAR(filtered.volume_m3, all.volume_m3, 1e-12 * all.volume_m3)
          << "kind " << kind << " n " << n;
      EXPECT_EQ(filtered.vertices.size(), all.vertices.size()) << "kind " << kind << " n " << n;
      if (n == 65536 && kind == 0) {
        EXPECT_LT(kept.size(), p.size() / 4);  // it does filter
      }
    }
}

TEST(HullPrefilter, FlatSetIsReturnedWhole) {
  std::mt19937 rng(5);
  const auto p = cloud(3, 4000, rng);
  EXPECT_EQ(hull_candidates(p).size(), p.size());
}

TEST(HullPrefilter, WorkspaceHullsEqualQhullOnEverySample) {
  const WorkspaceResult r = foldhand::testing::compliant_workspace_with_samples(1 << 15);
  const WorkspaceOptions& o = r.options;
  std::vector<Eigen::Vector3d> all;
  for (const auto& f : r.fingers) {
    EXPECT_NEAR(f.volume.hull_m3, qhull_hull_3d(f.points).volume_m3, 1e-12 * f.volume.hull_m3)
        << f.name;
    const size_t per = f.points.size() / o.replicates;
    for (int k = 0; k < o.replicates; ++k) {
      const std::vector<Eigen::Vector3d> rep(f.points.begin() + k * per,
                                             f.points.begin() + (k + 1) * per);
      EXPECT_NEAR(f.volume.hull_replicates_m3[k], qhull_hull_3d(rep).volume_m3,
                  1e-12 * f.volume.hull_m3)
          << f.name << " replicate " << k;
    }
    all.insert(all.end(), f.points.begin(), f.points.end());
  }
  EXPECT_NEAR(r.hand.hull_m3, qhull_hull_3d(all).volume_m3, 1e-12 * r.hand.hull_m3);
}

// The workspace's samples are scrambled Sobol' points in index order, and every 2^k-th of them
// lies in one 2^−k slice of the first coordinate: a subsample taken with a stride of 8 spanned an
// eighth of a joint's range, and the filter kept 66–92 % of a block (2^14 or 2^16 points; 5–25 %
// with the scattered subsample). Checked per finger and replicate on the blocks as the workspace
// drew them.
TEST(HullPrefilter, FiltersSobolBlocksInIndexOrder) {
  const WorkspaceResult r = foldhand::testing::compliant_workspace_with_samples(1 << 16);
  const WorkspaceOptions& o = r.options;
  for (const auto& f : r.fingers) {
    const size_t per = f.points.size() / static_cast<size_t>(o.replicates);
    for (int k = 0; k < o.replicates; ++k) {
      const std::vector<Eigen::Vector3d> rep(f.points.begin() + k * per,
                                             f.points.begin() + (k + 1) * per);
      const double kept = static_cast<double>(hull_candidates(rep).size()) / per;
      EXPECT_LT(kept, 0.4) << f.name << " replicate " << k;
    }
  }
}

// Inputs with a period: every k-th point the same interior point (as when each posture adds a
// group of points). A subsample with a fixed stride that k divides sees that one point, P0 is
// flat and nothing is dropped (table1's groups of 7 with a stride of 7: 14 321 of 14 336 kept);
// the scattered subsample still filters, for every period.
TEST(HullPrefilter, FiltersInputsWithAPeriod) {
  std::mt19937 rng(8);
  for (int period : {2, 3, 5, 7, 8, 14, 15, 16}) {
    auto p = cloud(0, 14336, rng);
    const Eigen::Vector3d centre(0.01, 0.1, 0.02);  // the ball's (tests/support/point_clouds.hpp)
    for (size_t i = 0; i < p.size(); i += static_cast<size_t>(period)) p[i] = centre;
    const auto kept = hull_candidates(p);
    EXPECT_LT(kept.size(), p.size() / 2) << "period " << period;
    EXPECT_NEAR(convex_hull_3d(kept).volume_m3, qhull_hull_3d(p).volume_m3,
                1e-12 * qhull_hull_3d(p).volume_m3)
        << "period " << period;
  }
}
