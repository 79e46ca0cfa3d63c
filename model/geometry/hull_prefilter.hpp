#pragma once
// Interior points dropped before Quickhull (issue 18, aim 1): Qhull spends ~400 ns per input
// point, yet only a few per cent of a Monte Carlo workspace's samples are hull vertices.
//
// Proven safe: extreme samples (of a subset) along fixed directions are samples, so their hull P
// lies inside the hull H of all samples. A sample strictly inside P (below every facet plane of P
// by more than a margin far above the planes' rounding) is a convex combination of P's vertices,
// which are kept; removing it leaves H unchanged. So hull(kept) = hull(all): the same polytope,
// the same volume to Qhull's rounding (tests/model/hull_prefilter_test.cpp).
#include <Eigen/Core>
#include <vector>

namespace foldhand::model::inline geometry {

// The points of `points` not strictly inside the hull P of the extremes of every 8th point along
// 50 directions (the 26 towards the unit cube's faces, edges and corners and 24 more between them),
// in their input order. Returns all points when that hull is flat or there are fewer than 256
// points.
std::vector<Eigen::Vector3d> hull_candidates(const std::vector<Eigen::Vector3d>& points);

}  // namespace foldhand::model::inline geometry
