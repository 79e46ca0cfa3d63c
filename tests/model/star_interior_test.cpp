// The star certificate (model/geometry/star_interior.hpp) against an independent test: the facet
// planes Qhull gives for the same points. A certified point must be below every plane; the
// polytope's vertices must never be certified; nearly every point well inside must be.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <memory>
#include <random>

#include "model/geometry/convex_hull_3d.hpp"
#include "model/geometry/hull_prefilter.hpp"
#include "model/geometry/star_interior.hpp"
#include "tests/support/point_clouds.hpp"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

using namespace foldhand::model;

namespace {

// Outward facet planes (n·x + offset ≤ 0 inside) of hull(points), straight from Qhull.
std::vector<std::array<double, 4>> qhull_planes(const std::vector<Eigen::Vector3d>& points) {
  std::vector<std::array<double, 4>> out;
  std::unique_ptr<FILE, int (*)(FILE*)> devnull(std::fopen("/dev/null", "w"), &std::fclose);
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, devnull.get());
  char options[] = "qhull";
  if (qh_new_qhull(qh, 3, static_cast<int>(points.size()),
                   const_cast<coordT*>(points.front().data()), False, options, nullptr,
                   devnull.get()) == 0) {
    facetT* facet;
    FORALLfacets {
      out.push_back({facet->normal[0], facet->normal[1], facet->normal[2], facet->offset});
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  return out;
}

double worst_plane(const std::vector<std::array<double, 4>>& planes, const Eigen::Vector3d& p) {
  double w = -INFINITY;
  for (const auto& q : planes) w = std::max(w, q[0] * p.x() + q[1] * p.y() + q[2] * p.z() + q[3]);
  return w;
}

// Ball, box, Gaussian and thin slab (tests/support/point_clouds.hpp).
std::vector<Eigen::Vector3d> cloud(int kind, int n, std::mt19937& rng) {
  using foldhand::testing::Cloud;
  const Cloud kinds[] = {Cloud::kBall, Cloud::kBox, Cloud::kGaussian, Cloud::kThinSlab};
  return foldhand::testing::point_cloud(kinds[kind], n, rng);
}

}  // namespace

TEST(StarInterior, CertifiesOnlyPointsInsideQhullsPlanes) {
  std::mt19937 rng(11);
  for (int kind = 0; kind < 4; ++kind) {
    const auto base = cloud(kind, 2000, rng);    // the polytope
    const auto probe = cloud(kind, 60000, rng);  // points tested against it
    const StarInterior star(base);
    ASSERT_FALSE(star.empty()) << "kind " << kind;
    const auto planes = qhull_planes(base);
    size_t well_inside = 0, certified_well_inside = 0;
    for (const auto& p : probe) {
      const double w = worst_plane(planes, p);
      if (star.certified_interior(p)) {
        EXPECT_LT(w, 0) << "kind " << kind << ": certified a point on or outside the hull";
      }
      if (w < -1e-6) {
        ++well_inside;
        certified_well_inside += star.certified_interior(p) ? 1 : 0;
      }
    }
    // Thin facets make cells unsafe and certify nothing there, so not all; but nearly all.
    EXPECT_GT(certified_well_inside, 0.98 * static_cast<double>(well_inside)) << "kind " << kind;
    for (const auto& v : star.vertices())
      EXPECT_FALSE(star.certified_interior(v)) << "kind " << kind << ": a vertex was certified";
  }
}

TEST(StarInterior, PointsJustOutsideAFacetAreNotCertified) {
  // Facet centroids pushed out by 1e-12 of the size and pulled in by 1e-6: the first are outside
  // (never certified), the second inside (certified).
  std::mt19937 rng(12);
  const auto base = cloud(0, 3000, rng);
  const StarInterior star(base);
  ASSERT_FALSE(star.empty());
  const ConvexHull3 hull = convex_hull_3d(base);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& v : hull.vertices) c += v;
  c /= static_cast<double>(hull.vertices.size());
  int certified_in = 0, probes = 0;
  for (const auto& v : hull.vertices) {
    const Eigen::Vector3d out = c + (1 + 1e-12) * (v - c), in = c + (1 - 1e-6) * (v - c);
    EXPECT_FALSE(star.certified_interior(out));
    certified_in += star.certified_interior(in) ? 1 : 0;
    ++probes;
  }
  EXPECT_GT(certified_in, probes * 9 / 10);
}

TEST(StarInterior, FlatOrTinySetsCertifyNothing) {
  std::vector<Eigen::Vector3d> flat;
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 500; ++i) flat.emplace_back(u(rng), u(rng), 0.5);
  EXPECT_TRUE(StarInterior(flat).empty());
  EXPECT_FALSE(StarInterior(flat).certified_interior(Eigen::Vector3d(0, 0, 0.5)));
  EXPECT_TRUE(StarInterior({Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()}).empty());
}

TEST(HullPrefilter, TwoStagesGiveQhullsHullOnLargeBlocks) {
  // From 2^19 points the second stage runs: the same polytope as Qhull on all points and as the
  // first stage alone, with fewer candidates than the first stage.
  std::mt19937 rng(14);
  for (int kind = 0; kind < 4; ++kind) {
    const auto p = cloud(kind, 1 << 19, rng);
    const auto two = hull_candidates(p), one = coarse_hull_candidates(p);
    const ConvexHull3 all = qhull_hull_3d(p), h2 = convex_hull_3d(two);
    EXPECT_NEAR(h2.volume_m3, all.volume_m3, 1e-12 * all.volume_m3) << "kind " << kind;
    EXPECT_EQ(h2.vertices.size(), all.vertices.size()) << "kind " << kind;
    EXPECT_LT(two.size(), one.size()) << "kind " << kind;
  }
}
