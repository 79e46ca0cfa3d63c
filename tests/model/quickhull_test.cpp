// This project's Quickhull (model/geometry/quickhull.hpp) against Qhull on the same points: the
// same vertices and the same volume and area to rounding on random clouds, fingertip samples and
// their interior-filtered candidates; refusals (flat, lattice, duplicate and coplanar inputs) left
// to Qhull, so convex_hull_3d still gives Qhull's polytope; the mesh closed and convex.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <random>

#include "model/geometry/convex_hull_3d.hpp"
#include "model/geometry/hull_prefilter.hpp"
#include "model/geometry/quickhull.hpp"
#include "model/hand/default_hand.hpp"
#include "model/workspace/reachable_workspace.hpp"
#include "tests/support/point_clouds.hpp"

using namespace foldhand::model;

namespace {
using foldhand::testing::Cloud;

std::vector<std::array<double, 3>> sorted(const std::vector<Eigen::Vector3d>& v) {
  std::vector<std::array<double, 3>> out;
  for (const auto& p : v) out.push_back({p.x(), p.y(), p.z()});
  std::sort(out.begin(), out.end());
  return out;
}

// Every input point on or below every facet plane (within `slack`), the facets' links closed.
void expect_encloses(const HullMesh& m, const std::vector<Eigen::Vector3d>& p, double slack,
                     const std::string& what = "") {
  double worst = -INFINITY;
  for (const auto& f : m.facets)
    for (const auto& q : p) worst = std::max(worst, f.normal.dot(q) - f.offset);
  EXPECT_LE(worst, slack) << what;
  // Euler's formula for a triangulated sphere: F = 2V − 4.
  EXPECT_EQ(m.facets.size(), 2 * m.vertices.size() - 4);
}

void expect_same_as_qhull(const std::vector<Eigen::Vector3d>& p, const std::string& what) {
  const std::optional<HullMesh> m = quickhull(p);
  ASSERT_TRUE(m.has_value()) << what;
  const ConvexHull3 q = qhull_hull_3d(p);
  ASSERT_FALSE(q.degenerate) << what;
  EXPECT_NEAR(m->volume_m3, q.volume_m3, 1e-12 * q.volume_m3) << what;
  EXPECT_NEAR(m->area_m2, q.area_m2, 1e-12 * q.area_m2) << what;
  std::vector<Eigen::Vector3d> mv;
  for (int i : m->vertices) mv.push_back(p[static_cast<size_t>(i)]);
  EXPECT_EQ(sorted(mv), sorted(q.vertices)) << what;
  const ConvexHull3 c = convex_hull_3d(p);
  EXPECT_EQ(c.volume_m3, m->volume_m3) << what;  // convex_hull_3d took this mesh
}

}  // namespace

TEST(Quickhull, SameHullAsQhullOnRandomClouds) {
  std::mt19937 rng(11);
  for (Cloud kind : {Cloud::kBall, Cloud::kBox, Cloud::kGaussian, Cloud::kThinSlab})
    for (int n : {5, 12, 100, 2000, 30000})
      for (int rep = 0; rep < 3; ++rep) {
        const auto p = foldhand::testing::point_cloud(kind, n, rng);
        expect_same_as_qhull(
            p, "kind " + std::to_string(static_cast<int>(kind)) + " n " + std::to_string(n));
      }
}

TEST(Quickhull, PointsOnASphereAreAllVertices) {
  // Every point is extreme: the case with the most vertices per point, and a volume with a known
  // limit.
  std::mt19937 rng(12);
  std::normal_distribution<double> nd(0, 1);
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 4000; ++i)
    p.push_back(Eigen::Vector3d(nd(rng), nd(rng), nd(rng)).normalized() * 0.04);
  expect_same_as_qhull(p, "sphere");
  const auto m = quickhull(p);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->vertices.size(), p.size());
  const double ball = 4.0 / 3.0 * M_PI * 0.04 * 0.04 * 0.04;
  EXPECT_LT(m->volume_m3, ball);
  EXPECT_GT(m->volume_m3, 0.995 * ball);  // an inscribed polytope falls short by O(1/n)
  expect_encloses(*m, p, 1e-15);
}

TEST(Quickhull, EnclosesEveryPointAndClosesOnFingertipSamples) {
  WorkspaceOptions o;
  o.state = HandState::kCompliant;
  o.samples = 1 << 14;
  o.replicates = 1;
  o.keep_points = true;
  const WorkspaceResult r = reachable_workspace(default_hand(), o);
  for (const auto& f : r.fingers) {
    const auto m = quickhull(f.points);
    ASSERT_TRUE(m) << f.name;
    expect_encloses(*m, f.points, 1e-15);
    expect_same_as_qhull(f.points, f.name);
    // The interior filter's candidates give the same polytope.
    expect_same_as_qhull(hull_candidates(f.points), f.name + " candidates");
    EXPECT_NEAR(quickhull(hull_candidates(f.points))->volume_m3, m->volume_m3,
                1e-13 * m->volume_m3);
  }
}

TEST(Quickhull, RefusesFlatAndLeavesItToQhull) {
  std::mt19937 rng(13);
  const auto flat = foldhand::testing::point_cloud(Cloud::kFlat, 1000, rng);
  EXPECT_FALSE(quickhull(flat).has_value());
  EXPECT_TRUE(convex_hull_3d(flat).degenerate);
  EXPECT_FALSE(
      quickhull({Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()})
          .has_value());
  std::vector<Eigen::Vector3d> nan = foldhand::testing::point_cloud(Cloud::kBall, 100, rng);
  nan[7].y() = NAN;
  EXPECT_FALSE(quickhull(nan).has_value());
}

TEST(Quickhull, DegenerateInputsGiveQhullsPolytope) {
  // A lattice (coplanar quadruples on every face, collinear rows), a cube's corners with
  // duplicates, and points on a cube's faces: whichever engine decides, the volume is the box's.
  std::vector<Eigen::Vector3d> lattice;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 4; ++k) lattice.emplace_back(0.01 * i, 0.01 * j, 0.01 * k);
  EXPECT_NEAR(convex_hull_3d(lattice).volume_m3, 0.05 * 0.04 * 0.03, 1e-15);
  EXPECT_NEAR(convex_hull_3d(lattice).volume_m3, qhull_hull_3d(lattice).volume_m3, 1e-18);

  std::vector<Eigen::Vector3d> corners;
  for (int rep = 0; rep < 3; ++rep)
    for (int c = 0; c < 8; ++c) corners.emplace_back(c & 1, (c >> 1) & 1, (c >> 2) & 1);
  const ConvexHull3 cube = convex_hull_3d(corners);
  EXPECT_NEAR(cube.volume_m3, 1.0, 1e-14);
  EXPECT_EQ(cube.vertices.size(), 8u);

  std::mt19937 rng(14);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Eigen::Vector3d> faces = corners;
  for (int i = 0; i < 3000; ++i) {
    Eigen::Vector3d v(u(rng), u(rng), u(rng));
    v[i % 3] = (i / 3) % 2;  // on a face
    faces.push_back(v);
  }
  const ConvexHull3 fc = convex_hull_3d(faces);
  EXPECT_NEAR(fc.volume_m3, 1.0, 1e-12);
  EXPECT_NEAR(fc.area_m2, 6.0, 1e-11);
}

TEST(Quickhull, VerticesAscendAndFacetsFaceOutward) {
  std::mt19937 rng(15);
  const auto p = foldhand::testing::point_cloud(Cloud::kBox, 5000, rng);
  const auto m = quickhull(p);
  ASSERT_TRUE(m);
  EXPECT_TRUE(std::is_sorted(m->vertices.begin(), m->vertices.end()));
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& q : p) mean += q / static_cast<double>(p.size());
  for (const auto& f : m->facets) {
    EXPECT_NEAR(f.normal.norm(), 1.0, 1e-15);
    EXPECT_LT(f.normal.dot(mean) - f.offset, 0);
    const Eigen::Vector3d a = p[static_cast<size_t>(f.vertices[0])];
    const Eigen::Vector3d b = p[static_cast<size_t>(f.vertices[1])];
    const Eigen::Vector3d c = p[static_cast<size_t>(f.vertices[2])];
    EXPECT_GT((b - a).cross(c - a).dot(f.normal), 0);  // counter-clockwise from outside
  }
  expect_encloses(*m, p, 1e-15);
}

TEST(Quickhull, StructuredAndNearlyDegenerateInputsMatchQhull) {
  // Jittered lattices (10^-15 … 10^-5 of the size), points on a few planes, along a few lines,
  // clustered duplicates and tiny sets: wherever this Quickhull gives a mesh it encloses every
  // point and has Qhull's volume; otherwise convex_hull_3d is Qhull's answer.
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> nd(0, 1);
  int meshes = 0, refusals = 0;
  for (int trial = 0; trial < 120; ++trial) {
    std::vector<Eigen::Vector3d> p;
    const int kind = trial % 6;
    const double jitter = std::pow(10.0, -15.0 + (trial / 6) % 11);
    if (kind == 0) {
      for (int i = 0; i < 7; ++i)
        for (int j = 0; j < 6; ++j)
          for (int k = 0; k < 5; ++k) p.emplace_back(0.01 * i, 0.01 * j, 0.01 * k);
    } else if (kind == 1) {
      for (int plane = 0; plane < 4; ++plane) {
        const Eigen::Vector3d n = Eigen::Vector3d(nd(rng), nd(rng), nd(rng)).normalized();
        const Eigen::Vector3d a = n.unitOrthogonal(), b = n.cross(a);
        for (int i = 0; i < 200; ++i) p.push_back(0.05 * (u(rng) * a + u(rng) * b) + 0.02 * n);
      }
    } else if (kind == 2) {
      for (int line = 0; line < 6; ++line) {
        const Eigen::Vector3d o(u(rng), u(rng), u(rng)), d(nd(rng), nd(rng), nd(rng));
        for (int i = 0; i < 100; ++i) p.push_back(0.05 * (o + u(rng) * d));
      }
    } else if (kind == 3) {
      for (int c = 0; c < 30; ++c) {
        const Eigen::Vector3d q = 0.05 * Eigen::Vector3d(nd(rng), nd(rng), nd(rng)).normalized();
        for (int i = 0; i < 20; ++i) p.push_back(q);
      }
    } else if (kind == 4) {
      for (int i = 0; i < 4 + trial % 7; ++i) p.emplace_back(u(rng), u(rng), u(rng));
    } else {
      // A cube's faces densely, and its corners.
      for (int c = 0; c < 8; ++c) p.emplace_back(c & 1, (c >> 1) & 1, (c >> 2) & 1);
      for (int i = 0; i < 600; ++i) {
        Eigen::Vector3d v(u(rng), u(rng), u(rng));
        v[i % 3] = (i / 3) % 2;
        p.push_back(0.05 * v);
      }
    }
    double size = 0;
    for (const auto& q : p) size = std::max(size, q.cwiseAbs().maxCoeff());
    for (auto& q : p) q += jitter * size * Eigen::Vector3d(nd(rng), nd(rng), nd(rng));
    const std::string what = "trial " + std::to_string(trial) + " kind " + std::to_string(kind);
    const ConvexHull3 ref = qhull_hull_3d(p), got = convex_hull_3d(p);
    EXPECT_EQ(got.degenerate, ref.degenerate) << what;
    if (!ref.degenerate) {
      EXPECT_NEAR(got.volume_m3, ref.volume_m3, 1e-9 * ref.volume_m3 + 1e-30) << what;
    }
    if (const auto m = quickhull(p)) {
      ++meshes;
      // The bound of quickhull.hpp: a point left out is within the tolerance plus the normals'
      // rounding, ≤ 1e-9 of its distance, outside (reached here by facets joining two points of
      // one cluster to a far one: their smallest angle ~1e-6).
      expect_encloses(*m, p, 1e-9 * size, what + " jitter " + std::to_string(jitter));
      EXPECT_NEAR(m->volume_m3, ref.volume_m3, 1e-9 * ref.volume_m3) << what;
    } else {
      ++refusals;
    }
  }
  // Both paths were exercised.
  EXPECT_GT(meshes, 10);
  EXPECT_GT(refusals, 10);
}
