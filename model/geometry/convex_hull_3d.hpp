#pragma once
// Convex hull of a 3-D point cloud by Quickhull (Barber, Dobkin & Huhdanpaa 1996) through Qhull's
// reentrant C API (libqhull_r), so it is safe to run one hull per thread.
#include <Eigen/Core>
#include <vector>

namespace foldhand::model::inline geometry {

struct ConvexHull3 {
  double volume_m3 = 0;
  double area_m2 = 0;
  bool degenerate = false;  // fewer than 4 affinely independent points: volume 0
  std::vector<Eigen::Vector3d> vertices;
};

// `points` is read as a contiguous array of xyz triples.
ConvexHull3 convex_hull_3d(const std::vector<Eigen::Vector3d>& points);

}  // namespace foldhand::model::inline geometry
