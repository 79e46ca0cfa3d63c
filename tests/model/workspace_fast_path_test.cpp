// The workspace's fast paths (issue 18, aim 1) against their plain references: bitmap voxel keys
// against sort + unique on random, clustered, far-apart and non-finite points; whole workspaces
// on the default and variant hands against Qhull and sort + unique on every kept sample.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "model/geometry/convex_hull_3d.hpp"
#include "model/geometry/voxel_volume.hpp"
#include "model/hand/default_hand.hpp"
#include "model/workspace/reachable_workspace.hpp"
#include "tests/support/variant_hands.hpp"

using namespace foldhand;
using namespace foldhand::model;

namespace {

std::vector<Eigen::Vector3d> random_points(int n, double scale, const Eigen::Vector3d& centre,
                                           std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < n; ++i) p.push_back(centre + scale * Eigen::Vector3d(u(rng), u(rng), u(rng)));
  return p;
}

}  // namespace

TEST(VoxelKeysFastPath, EqualsSortAndUniqueOnRandomPoints) {
  std::mt19937 rng(11);
  const Eigen::Vector3d off(0.013, -0.071, 0.002);
  for (int n : {1, 2, 17, 1000, 65536})
    for (double scale : {1e-3, 0.02, 0.1})
      for (double h : {1e-3, 2e-3, 7.3e-3}) {
        const auto p = random_points(n, scale, off, rng);
        EXPECT_EQ(voxel_keys(p, h), voxel_keys_by_sort(p, h))
            << "n " << n << " scale " << scale << " h " << h;
      }
}

TEST(VoxelKeysFastPath, EqualsSortOnCellBoundariesDuplicatesAndNegativeCells) {
  // Points exactly on cell faces, repeated, on both sides of the origin.
  std::vector<Eigen::Vector3d> p;
  for (int i = -5; i <= 5; ++i)
    for (int j = -3; j <= 3; ++j) {
      p.emplace_back(i * 2e-3, j * 2e-3, -(i + j) * 2e-3);
      p.emplace_back(i * 2e-3, j * 2e-3, -(i + j) * 2e-3);
      p.emplace_back(std::nextafter(i * 2e-3, -1.0), j * 2e-3, 0.0);
    }
  // Where floor and truncation part (the fast path floors without libm): −0, the smallest
  // negatives, exact negative cells and a hair either side of them.
  p.emplace_back(-0.0, -1e-300, -4e-3);
  p.emplace_back(-std::numeric_limits<double>::denorm_min(), std::nextafter(-4e-3, 0.0),
                 std::nextafter(-4e-3, -1.0));
  EXPECT_EQ(voxel_keys(p, 2e-3), voxel_keys_by_sort(p, 2e-3));
}

TEST(VoxelKeysFastPath, FarApartSparseAndOutOfRangePointsFallBackToTheSort) {
  std::mt19937 rng(12);
  // Two clusters 100 m apart: the bounding grid is far too large for a bitmap.
  auto p = random_points(500, 0.01, Eigen::Vector3d(0, 0, 0), rng);
  const auto q = random_points(500, 0.01, Eigen::Vector3d(100, -50, 3), rng);
  p.insert(p.end(), q.begin(), q.end());
  EXPECT_EQ(voxel_keys(p, 1e-3), voxel_keys_by_sort(p, 1e-3));
  // Beyond ±2^20 cells the keys wrap; both paths must wrap alike. NaN and inf alike.
  p.emplace_back(5000.0, 0.0, 0.0);
  EXPECT_EQ(voxel_keys(p, 1e-3), voxel_keys_by_sort(p, 1e-3));
  p.emplace_back(std::nan(""), 0.0, 0.0);
  EXPECT_EQ(voxel_keys(p, 1e-3).size(), voxel_keys_by_sort(p, 1e-3).size());
  EXPECT_TRUE(voxel_keys({}, 1e-3).empty());
}

// A NaN coordinate in a compact cloud, among the points the bounds pass reads four at a time or
// in its tail, or an infinite one, sends voxel_keys to the sort (a bitmap cell of NaN would be
// out of range).
TEST(VoxelKeysFastPath, NonFiniteCoordinatesFallBackToTheSort) {
  std::mt19937 rng(13);
  for (const size_t at : {size_t(5), size_t(998), size_t(1001)})
    for (const double bad : {std::nan(""), double(INFINITY), -double(INFINITY)})
      for (int axis = 0; axis < 3; ++axis) {
        auto p = random_points(1002, 0.01, Eigen::Vector3d(0, 0, 0), rng);
        p[at][axis] = bad;
        EXPECT_EQ(voxel_keys(p, 1e-3), voxel_keys_by_sort(p, 1e-3))
            << "at " << at << " axis " << axis << " value " << bad;
      }
}

TEST(VoxelUnionFastPath, EqualsTheMergeOnOverlappingSparseAndWrappedSets) {
  std::mt19937 rng(13);
  // Overlapping clusters (the bitmap path), one set empty, duplicates across sets.
  std::vector<std::vector<uint64_t>> sets;
  for (int k = 0; k < 6; ++k)
    sets.push_back(
        voxel_keys(random_points(3000, 0.02, Eigen::Vector3d(0.01 * k, 0, -0.05), rng), 2e-3));
  sets.push_back({});
  sets.push_back(sets[2]);
  EXPECT_EQ(voxel_union(sets), voxel_union_by_merge(sets));
  EXPECT_EQ(voxel_union_size(sets), voxel_union_by_merge(sets).size());
  EXPECT_GT(voxel_union(sets).size(), sets[0].size());
  // A set far away (the grid too sparse for a bitmap: the merge), and keys that wrapped.
  sets.push_back(voxel_keys(random_points(200, 0.01, Eigen::Vector3d(100, -50, 3), rng), 1e-3));
  sets.push_back(voxel_keys({Eigen::Vector3d(5000.0, -7000.0, 0.0)}, 1e-3));
  EXPECT_EQ(voxel_union(sets), voxel_union_by_merge(sets));
  EXPECT_EQ(voxel_union_size(sets), voxel_union_by_merge(sets).size());
  // Wrapped keys within a bitmap-sized grid: the fields are read back from the keys.
  const std::vector<std::vector<uint64_t>> wrapped{
      voxel_keys({Eigen::Vector3d(2097.151, 0, 0), Eigen::Vector3d(2097.153, 0, 0)}, 1e-3),
      voxel_keys({Eigen::Vector3d(2097.152, 0.001, 0)}, 1e-3)};
  EXPECT_EQ(voxel_union(wrapped), voxel_union_by_merge(wrapped));
  EXPECT_EQ(voxel_union_size(wrapped), voxel_union_by_merge(wrapped).size());
  EXPECT_TRUE(voxel_union({}).empty());
  EXPECT_TRUE(voxel_union({{}, {}}).empty());
  using Sets = std::vector<std::vector<uint64_t>>;
  EXPECT_EQ(voxel_union_size(Sets{}), 0u);
  EXPECT_EQ(voxel_union_size(Sets{{}, {}}), 0u);
}

TEST(WorkspaceFastPath, VolumesEqualQhullAndSortedVoxelsOnAllSamplesOnVariantHands) {
  const std::vector<std::pair<std::string, Hand>> hands = {
      {"default", default_hand()},
      {"three phalanges", foldhand::testing::variant_three_phalanges()},
      {"six fingers", foldhand::testing::variant_six_fingers()},
      {"fixed palm", foldhand::testing::variant_fixed_palm()}};
  for (const auto& [name, hand] : hands)
    for (HandState state : {HandState::kFixed, HandState::kCompliant}) {
      WorkspaceOptions o;
      o.state = state;
      o.samples = 1 << 14;
      o.sampler = SamplerKind::kRandom;
      o.keep_points = true;
      o.threads = 2;
      const WorkspaceResult r = reachable_workspace(hand, o);
      const std::string what = name + (state == HandState::kFixed ? " fixed" : " compliant");
      std::vector<Eigen::Vector3d> all;
      std::vector<std::vector<Eigen::Vector3d>> rep_points(static_cast<size_t>(o.replicates));
      for (const auto& f : r.fingers) {
        // Voxels: exactly the cells sort + unique finds on all the finger's samples.
        EXPECT_EQ(f.volume.voxel_m3,
                  voxel_volume(voxel_keys_by_sort(f.points, o.voxel_size_m).size(), o.voxel_size_m))
            << what << " " << f.name;
        const ConvexHull3 h = qhull_hull_3d(f.points);
        const double hv = h.degenerate ? 0.0 : h.volume_m3;
        EXPECT_NEAR(f.volume.hull_m3, hv, 1e-12 * std::max(hv, 1e-9)) << what << " " << f.name;
        const size_t per = f.points.size() / static_cast<size_t>(o.replicates);
        for (int k = 0; k < o.replicates; ++k) {
          const std::vector<Eigen::Vector3d> rep(f.points.begin() + k * per,
                                                 f.points.begin() + (k + 1) * per);
          EXPECT_EQ(f.volume.voxel_replicates_m3[static_cast<size_t>(k)],
                    voxel_volume(voxel_keys_by_sort(rep, o.voxel_size_m).size(), o.voxel_size_m))
              << what << " " << f.name << " replicate " << k;
          auto& rp = rep_points[static_cast<size_t>(k)];
          rp.insert(rp.end(), rep.begin(), rep.end());
        }
        // The bounding box is that of every sample.
        Eigen::Vector3d lo = f.points.front(), hi = f.points.front();
        for (const auto& p : f.points) {
          lo = lo.cwiseMin(p);
          hi = hi.cwiseMax(p);
        }
        EXPECT_EQ(f.min_m, lo) << what << " " << f.name;
        EXPECT_EQ(f.max_m, hi) << what << " " << f.name;
        all.insert(all.end(), f.points.begin(), f.points.end());
      }
      for (int k = 0; k < o.replicates; ++k)
        EXPECT_EQ(r.hand.voxel_replicates_m3[static_cast<size_t>(k)],
                  voxel_volume(
                      voxel_keys_by_sort(rep_points[static_cast<size_t>(k)], o.voxel_size_m).size(),
                      o.voxel_size_m))
            << what << " replicate " << k;
      EXPECT_EQ(r.hand.voxel_m3,
                voxel_volume(voxel_keys_by_sort(all, o.voxel_size_m).size(), o.voxel_size_m))
          << what;
      EXPECT_NEAR(r.hand.hull_m3, qhull_hull_3d(all).volume_m3, 1e-12 * r.hand.hull_m3) << what;
    }
}

TEST(ConvexHullFastPath, DegenerateAndCoplanarInputsStillGiveExactVolumes) {
  // A lattice on the unit cube: many exactly coplanar and collinear points, where the unmerged
  // (Q0) run has to give up and the merging run decides.
  std::vector<Eigen::Vector3d> lattice;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j)
      for (int k = 0; k <= 10; ++k) lattice.emplace_back(0.1 * i, 0.1 * j, 0.1 * k);
  const ConvexHull3 cube = convex_hull_3d(lattice);
  ASSERT_FALSE(cube.degenerate);
  EXPECT_NEAR(cube.volume_m3, 1.0, 1e-12);
  EXPECT_EQ(cube.vertices.size(), 8u);
  // The lattice jittered by 1e-14: the unmerged run stops with a precision error there (checked
  // with libqhull_r 8.0.2), so this is the merging run's answer.
  std::mt19937 rng(13);
  std::normal_distribution<double> jitter(0, 1e-14);
  for (auto& p : lattice) p += Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng));
  const ConvexHull3 rough = convex_hull_3d(lattice);
  ASSERT_FALSE(rough.degenerate);
  EXPECT_NEAR(rough.volume_m3, 1.0, 1e-12);
  // Duplicated points and a flat set.
  std::vector<Eigen::Vector3d> tet = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int r = 0; r < 3; ++r) tet.insert(tet.end(), tet.begin(), tet.begin() + 4);
  EXPECT_NEAR(convex_hull_3d(tet).volume_m3, 1.0 / 6.0, 1e-15);
  std::vector<Eigen::Vector3d> flat;
  for (int i = 0; i < 50; ++i) flat.emplace_back(0.01 * i, 0.003 * i * i, 0.0);
  EXPECT_TRUE(convex_hull_3d(flat).degenerate);
}
