// Volumes of analytic solids, sampler properties, and the reachable workspace of Fig. 3.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "model/geometry/convex_hull_3d.hpp"
#include "model/geometry/voxel_volume.hpp"
#include "model/hand/default_hand.hpp"
#include "model/palm/palm_equilibrium.hpp"
#include "model/palm/palm_interpolator.hpp"
#include "model/sampling/unit_cube_sampler.hpp"
#include "model/workspace/reachable_workspace.hpp"

using namespace foldhand::model;

TEST(ConvexHull, UnitCubeCornersAndInteriorPoints) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 8; ++i) pts.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 1000; ++i) pts.emplace_back(u(rng), u(rng), u(rng));
  const ConvexHull3 h = convex_hull_3d(pts);
  EXPECT_NEAR(h.volume_m3, 1.0, 1e-12);
  EXPECT_NEAR(h.area_m2, 6.0, 1e-12);
  EXPECT_EQ(h.vertices.size(), 8u);
}

TEST(ConvexHull, TetrahedronVolumeIsOneSixth) {
  const ConvexHull3 h = convex_hull_3d({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
  EXPECT_NEAR(h.volume_m3, 1.0 / 6.0, 1e-15);
}

TEST(ConvexHull, PointsOnASphereApproachTheBallVolume) {
  // 20 000 points on the unit sphere: the inscribed polytope misses O(1/N) of the volume;
  // tolerance 0.2 % (measured deficit ≈ 0.03 %).
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0, 1);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 20000; ++i)
    pts.push_back(Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized());
  const double ball = 4.0 / 3.0 * M_PI;
  const ConvexHull3 h = convex_hull_3d(pts);
  EXPECT_LT(h.volume_m3, ball);
  EXPECT_NEAR(h.volume_m3, ball, 2e-3 * ball);
}

TEST(ConvexHull, FlatInputIsDegenerateWithZeroVolume) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 100; ++i) pts.emplace_back(std::cos(i), std::sin(i), 0.0);
  const ConvexHull3 h = convex_hull_3d(pts);
  EXPECT_TRUE(h.degenerate);
  EXPECT_EQ(h.volume_m3, 0.0);
}

TEST(VoxelVolume, DenseBoxCountsEveryCell) {
  // Cell centres of a 10 × 10 × 10 block of 1 mm cells: exactly 1000 cells, 1e-6 m³.
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 10; ++k)
        for (int rep = 0; rep < 3; ++rep)
          pts.emplace_back((i + 0.25 + 0.2 * rep) * 1e-3, (j - 5 + 0.5) * 1e-3, (k + 0.5) * 1e-3);
  const auto keys = voxel_keys(pts, 1e-3);
  EXPECT_EQ(keys.size(), 1000u);
  EXPECT_NEAR(voxel_volume(keys.size(), 1e-3), 1e-6, 1e-18);
  EXPECT_EQ(voxel_union({keys, keys}).size(), 1000u);
}

TEST(Sampler, SobolIsUniformAndSeedReproducible) {
  for (SamplerKind kind : {SamplerKind::kSobol, SamplerKind::kRandom}) {
    const int n = 1 << 14, dims = 5;
    std::vector<double> a(n * dims), b(n * dims), c(n * dims);
    UnitCubeSampler(kind, dims, 42, 0).fill(0, n, a.data());
    UnitCubeSampler(kind, dims, 42, 0).fill(0, n, b.data());
    UnitCubeSampler(kind, dims, 43, 0).fill(0, n, c.data());
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
    // Mean of each coordinate is 1/2 within 4 standard errors of i.i.d. sampling (1/√(12 n)).
    for (int d = 0; d < dims; ++d) {
      double m = 0;
      for (int i = 0; i < n; ++i) {
        ASSERT_GE(a[i * dims + d], 0.0);
        ASSERT_LT(a[i * dims + d], 1.0);
        m += a[i * dims + d];
      }
      EXPECT_NEAR(m / n, 0.5, 4.0 / std::sqrt(12.0 * n));
    }
    // Blocks are position-independent: points 100..199 equal a fill starting at 100.
    std::vector<double> part(100 * dims);
    UnitCubeSampler(kind, dims, 42, 0).fill(100, 100, part.data());
    EXPECT_TRUE(std::equal(part.begin(), part.end(), a.begin() + 100 * dims));
  }
}

// The first 2^m points of a Sobol' sequence form a (0, m, s)-net, which Owen scrambling keeps:
// every 1-D projection puts exactly one point in each interval [k/2^m, (k+1)/2^m), and every 2-D
// projection one point in each 2^a × 2^(m−a) box of the first two coordinates. (Boost's engine
// starts after the origin; without the origin first, one interval is empty and one doubled.)
TEST(Sampler, SobolPointsFormANet) {
  for (int m : {4, 8, 11}) {
    const int n = 1 << m, dims = 6;
    std::vector<double> a(static_cast<size_t>(n) * dims);
    UnitCubeSampler(SamplerKind::kSobol, dims, 7, 3).fill(0, n, a.data());
    for (int d = 0; d < dims; ++d) {
      std::vector<int> count(n, 0);
      for (int i = 0; i < n; ++i) ++count[static_cast<size_t>(a[i * dims + d] * n)];
      for (int k = 0; k < n; ++k) ASSERT_EQ(count[k], 1) << "m " << m << " dim " << d << " k " << k;
    }
    for (int bits = 1; bits < m; ++bits) {
      const int nx = 1 << bits, ny = n / nx;
      std::vector<int> box(n, 0);
      for (int i = 0; i < n; ++i)
        ++box[static_cast<size_t>(static_cast<int>(a[i * dims] * nx) * ny +
                                  static_cast<int>(a[i * dims + 1] * ny))];
      for (int k = 0; k < n; ++k) ASSERT_EQ(box[k], 1) << "m " << m << " split " << bits;
    }
  }
}

TEST(Sampler, ScrambledSobolBeatsRandomOnASmoothIntegral) {
  // f = Π_d cos(x_d − ½) over the unit cube: E f = (2 sin ½)^dims exactly.
  const int n = 1 << 12, dims = 4;
  const double exact = std::pow(2 * std::sin(0.5), dims);
  auto err = [&](SamplerKind kind, uint64_t stream) {
    std::vector<double> u(n * dims);
    UnitCubeSampler(kind, dims, 9, stream).fill(0, n, u.data());
    double s = 0;
    for (int i = 0; i < n; ++i) {
      double p = 1;
      for (int d = 0; d < dims; ++d) p *= std::cos(u[i * dims + d] - 0.5);
      s += p;
    }
    return std::abs(s / n - exact);
  };
  double sobol = 0, random = 0;
  for (uint64_t r = 0; r < 8; ++r) {
    sobol += err(SamplerKind::kSobol, r);
    random += err(SamplerKind::kRandom, r);
  }
  EXPECT_LT(sobol, 0.1 * random);
}

TEST(PalmInterpolator, MatchesDirectEquilibriumBetweenRows) {
  const Hand h = default_hand();
  const PalmTable table = palm_fold_table(h, 65);
  const PalmInterpolator interp(table);
  const PalmGeometry g = make_palm_geometry(h);
  for (double f : {0.13, 0.37, 0.61, 0.89}) {
    const double a = f * interp.max_servo_angle();
    const PalmEquilibrium eq = solve_palm_equilibrium(g, a * g.pulley_radius);
    for (size_t j = 0; j < g.frames.size(); ++j)
      EXPECT_NEAR(interp.frame_angle(static_cast<int>(j), a), eq.state.frame_angles[j],
                  0.01 * M_PI / 180);
  }
}

namespace {
const PalmTable& default_table() {
  static const PalmTable t = palm_fold_table(default_hand(), WorkspaceOptions().palm_table_rows);
  return t;
}
WorkspaceResult run(HandState s, uint64_t seed = 1, SamplerKind k = SamplerKind::kSobol) {
  WorkspaceOptions o;
  o.state = s;
  o.samples = 1 << 15;
  o.seed = seed;
  o.sampler = k;
  return reachable_workspace(default_hand(), o, &default_table());
}
}  // namespace

TEST(ReachableWorkspace, GrowsFromFixedToCompliantToFolding) {
  // The paper's Fig. 3 claim: compliant bases enlarge the workspace, the folding palm more.
  const auto fixed = run(HandState::kFixed);
  const auto compliant = run(HandState::kCompliant);
  const auto folding = run(HandState::kFolding);
  EXPECT_LT(fixed.hand.hull_m3 + 3 * fixed.hand.hull_se_m3,
            compliant.hand.hull_m3 - 3 * compliant.hand.hull_se_m3);
  EXPECT_LT(compliant.hand.hull_m3 + 3 * compliant.hand.hull_se_m3,
            folding.hand.hull_m3 - 3 * folding.hand.hull_se_m3);
  EXPECT_LT(fixed.hand.voxel_m3, compliant.hand.voxel_m3);
  EXPECT_LT(compliant.hand.voxel_m3, folding.hand.voxel_m3);
  // Fixed state: flexion is planar, so every finger's own set has no volume.
  for (const auto& f : fixed.fingers) EXPECT_EQ(f.volume.hull_m3, 0.0);
  for (const auto& f : compliant.fingers) EXPECT_GT(f.volume.hull_m3, 0.0);
  // The hand's hull contains each finger's hull.
  for (const auto& f : folding.fingers) EXPECT_LE(f.volume.hull_m3, folding.hand.hull_m3);
}

TEST(ReachableWorkspace, SameSeedSameResultDifferentSeedDifferentResult) {
  for (SamplerKind k : {SamplerKind::kSobol, SamplerKind::kRandom}) {
    const auto a = run(HandState::kFolding, 5, k), b = run(HandState::kFolding, 5, k),
               c = run(HandState::kFolding, 6, k);
    EXPECT_EQ(a.hand.hull_m3, b.hand.hull_m3);
    EXPECT_EQ(a.hand.voxel_m3, b.hand.voxel_m3);
    EXPECT_EQ(a.hand.hull_replicates_m3, b.hand.hull_replicates_m3);
    EXPECT_NE(a.hand.hull_m3, c.hand.hull_m3);
    // Seeds agree within the sampling error.
    EXPECT_NEAR(a.hand.hull_m3, c.hand.hull_m3, 5 * (a.hand.hull_se_m3 + c.hand.hull_se_m3));
  }
}

TEST(ReachableWorkspace, ThreadCountDoesNotChangeTheResult) {
  WorkspaceOptions o;
  o.state = HandState::kCompliant;
  o.samples = 1 << 13;
  o.threads = 1;
  const auto one = reachable_workspace(default_hand(), o);
  o.threads = 3;
  const auto three = reachable_workspace(default_hand(), o);
  EXPECT_EQ(one.hand.hull_m3, three.hand.hull_m3);
  EXPECT_EQ(one.hand.voxel_m3, three.hand.voxel_m3);
}

// fill's Gray-code recurrence on bit-reversed direction numbers (issue 18) against Boost's engine
// one coordinate at a time, bit for bit: from 0 and from odd offsets, across a 2^k boundary,
// for 1 to 40 dimensions and several seeds and streams.
TEST(Sampler, SobolRecurrenceEqualsBoostsEngine) {
  for (int dims : {1, 2, 7, 12, 21, 40})
    for (uint64_t seed : {1u, 99u})
      for (uint64_t begin :
           {uint64_t(0), uint64_t(1), uint64_t(1000), uint64_t(65533), (uint64_t(1) << 31) - 7}) {
        const UnitCubeSampler s(SamplerKind::kSobol, dims, seed, seed + 3);
        const uint64_t n = 300;
        std::vector<double> a(n * static_cast<size_t>(dims)), b(a.size());
        s.fill(begin, n, a.data());
        s.fill_by_boost_engine(begin, n, b.data());
        ASSERT_EQ(a, b) << "dims " << dims << " seed " << seed << " begin " << begin;
      }
  // The last points before 2^32, where the recurrence ends.
  const UnitCubeSampler s(SamplerKind::kSobol, 3, 5, 0);
  std::vector<double> a(30), b(30);
  s.fill((uint64_t(1) << 32) - 11, 10, a.data());
  s.fill_by_boost_engine((uint64_t(1) << 32) - 11, 10, b.data());
  EXPECT_EQ(a, b);
}

// The counter-based generator, filled a group of points at a time in one vectorised pass
// (issue 18), against its definition written out here: coordinate d of point i is
// splitmix64(key ^ splitmix64(i·64 + d)) >> 11 times 2^−53, key = splitmix64(seed ^
// splitmix64(stream·0x2545f4914f6cdd1d + 1)). Partial groups, large indices, 1 to 12 dimensions.
TEST(Sampler, RandomFillIsTheCounterHash) {
  for (int dims : {1, 3, 5, 12})
    for (uint64_t begin : {uint64_t(0), uint64_t(63), uint64_t(1000), uint64_t(1) << 40}) {
      const uint64_t seed = 7 + static_cast<uint64_t>(dims), stream = 11;
      const UnitCubeSampler s(SamplerKind::kRandom, dims, seed, stream);
      const uint64_t n = 131;  // two full groups of 64 and a partial one
      std::vector<double> a(n * static_cast<size_t>(dims));
      s.fill(begin, n, a.data());
      const uint64_t key = splitmix64(seed ^ splitmix64(stream * 0x2545f4914f6cdd1dull + 1));
      for (uint64_t i = 0; i < n; ++i)
        for (int d = 0; d < dims; ++d) {
          const uint64_t r =
              splitmix64(key ^ splitmix64((begin + i) * 64 + static_cast<uint64_t>(d)));
          ASSERT_EQ(a[i * static_cast<size_t>(dims) + static_cast<size_t>(d)],
                    static_cast<double>(r >> 11) / 9007199254740992.0)
              << "dims " << dims << " begin " << begin << " point " << i << " coordinate " << d;
        }
    }
}
