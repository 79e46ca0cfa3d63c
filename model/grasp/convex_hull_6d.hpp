#pragma once
// Where the origin lies relative to the convex hull of points in R⁶ — the geometric core of the
// Ferrari–Canny ε metric (model/grasp/grasp_wrench_space.hpp). Computed with Qhull's reentrant C
// API (libqhull_r), one independent qhT per call, so it is thread-safe.
//
// Degenerate input (fewer than 7 points, or all points in a lower-dimensional affine subspace) has
// no 6-D hull: the result says so instead of throwing, and Qhull's diagnostics go to /dev/null, not
// to stderr.
#include <Eigen/Core>

namespace foldhand::model::grasp {

enum class HullStatus {
  kOk,          // a full-dimensional hull was built
  kDegenerate,  // fewer than 7 points, or Qhull found the input flat (lower-dimensional)
  kQhullError,  // Qhull stopped with another error (precision, topology, memory)
};

const char* to_string(HullStatus status);

struct OriginHullDistance {
  HullStatus status = HullStatus::kDegenerate;
  // min over facets of the signed distance from the origin to the facet hyperplane, positive when
  // the origin is on the inner side of every facet. Meaningful only when status == kOk.
  double signed_distance = 0;
  // status == kOk and signed_distance > inside_tolerance.
  bool origin_strictly_inside = false;
  int facets = 0;
  int qhull_exit_code = 0;
};

// `points` holds one point per column. `inside_tolerance` (same units as the points) separates
// "strictly inside" from "on the boundary"; pass a small multiple of the points' scale.
// Qhull options: "Q0" (no pre-merging), and "Qx" (exact pre-merges) if that stops on a precision
// error; `qhull_exit_code` is that of the last pass.
OriginHullDistance origin_to_hull_6d(const Eigen::Matrix<double, 6, Eigen::Dynamic>& points,
                                     double inside_tolerance);

}  // namespace foldhand::model::grasp
