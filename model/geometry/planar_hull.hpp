#pragma once
// Extreme points of a flat 3-D point set. Qhull has no volume to give a set that lies in a plane
// (in the fixed state every finger flexes in one plane), so the workspace used to keep all of such
// a finger's samples for the hand's hull. The vertices of the set's 2-D convex hull in its plane
// carry the same information: every sample is a convex combination of them, so the hand's hull is
// unchanged when they stand in for the samples, and memory no longer grows with the sample count
// (issue 19, limits).
#include <Eigen/Core>
#include <vector>

namespace foldhand::model::inline geometry {

// The vertices of the 2-D convex hull (Andrew's monotone chain; collinear points dropped) of
// `points` in their least-squares plane, as the input points themselves. Returns `points`
// unchanged when they are not flat: some point farther than `rel_tol` times the set's extent from
// that plane. One point (or all equal) gives that point; a collinear set, its two ends.
std::vector<Eigen::Vector3d> planar_hull_points(const std::vector<Eigen::Vector3d>& points,
                                                double rel_tol = 1e-9);

}  // namespace foldhand::model::inline geometry
