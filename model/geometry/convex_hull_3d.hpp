#pragma once
// Convex hull of a 3-D point cloud by Quickhull (Barber, Dobkin & Huhdanpaa 1996): this project's
// builder, with Qhull's reentrant C API (libqhull_r) where it refuses. Both are safe to run one
// hull per thread.
#include <Eigen/Core>
#include <vector>

namespace foldhand::model::inline geometry {

struct ConvexHull3 {
  double volume_m3 = 0;
  double area_m2 = 0;
  bool degenerate = false;  // fewer than 4 affinely independent points: volume 0
  std::vector<Eigen::Vector3d> vertices;
};

// `points` is read as a contiguous array of xyz triples. This project's Quickhull
// (model/geometry/quickhull.hpp), or Qhull where that refuses: the same polytope either way.
ConvexHull3 convex_hull_3d(const std::vector<Eigen::Vector3d>& points);

// Qhull alone: the fallback above, and the tests' and benchmarks' reference.
ConvexHull3 qhull_hull_3d(const std::vector<Eigen::Vector3d>& points);

}  // namespace foldhand::model::inline geometry
