#pragma once
// Interior points dropped before Quickhull (issue 18, aim 1): a hull costs ≈ 0.1–0.2 µs (this
// project's, model/geometry/quickhull.hpp) to 1 µs (Qhull) per input point, yet only a few per
// cent of a Monte Carlo workspace's samples are hull vertices.
//
// Proven safe: extreme samples (of a subset) along fixed directions are samples, so their hull P
// lies inside the hull H of all samples. A sample strictly inside P (below every facet plane of P
// by more than a margin far above the planes' rounding) is a convex combination of P's vertices,
// which are kept; removing it leaves H unchanged. So hull(kept) = hull(all): the same polytope,
// the same volume to Qhull's rounding (tests/model/hull_prefilter_test.cpp).
#include <Eigen/Core>
#include <vector>

namespace foldhand::model::inline geometry {

// The points of `points` not strictly inside the hull P0 of the extremes of about every 7th point
// (irregular steps, so that Sobol' order or periodic groups do not line up with them) along 50
// directions (the 26 towards the unit cube's faces, edges and corners and 24 more between them), in
// their input order. From 2^19 points on, also without those certified strictly inside the hull P1
// of about every 15th point (model/geometry/star_interior.hpp), P1's vertices kept: the same
// argument with P0 ∪ P1. Returns all points when P0 is flat or there are fewer than 256 points.
std::vector<Eigen::Vector3d> hull_candidates(const std::vector<Eigen::Vector3d>& points);
// The same, into `out` (its storage reused: a workspace run filters dozens of blocks).
void hull_candidates(const std::vector<Eigen::Vector3d>& points, std::vector<Eigen::Vector3d>& out);

// The first stage alone (P0), whatever the size: the benchmark's and the tests' comparison.
std::vector<Eigen::Vector3d> coarse_hull_candidates(const std::vector<Eigen::Vector3d>& points);

}  // namespace foldhand::model::inline geometry
