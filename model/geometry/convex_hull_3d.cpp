#include "model/geometry/convex_hull_3d.hpp"

#include <cstdio>
#include <memory>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace foldhand::model::inline geometry {

namespace {

ConvexHull3 run_qhull(const std::vector<Eigen::Vector3d>& points, const char* opts) {
  ConvexHull3 out;
  // Qhull reports failures (flat input, precision) on its error file; we turn them into
  // `degenerate`.
  std::unique_ptr<FILE, int (*)(FILE*)> devnull(std::fopen("/dev/null", "w"), &std::fclose);
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, devnull.get());
  // FA: compute area and volume; Qt: triangulated output; the input array is not copied
  // (ismalloc False) nor modified by these options.
  char options[32];
  std::snprintf(options, sizeof options, "%s", opts);
  const int code = qh_new_qhull(qh, 3, static_cast<int>(points.size()),
                                const_cast<coordT*>(points.front().data()), False, options, nullptr,
                                devnull.get());
  if (code == 0) {
    out.volume_m3 = qh->totvol;
    out.area_m2 = qh->totarea;
    vertexT* vertex;
    FORALLvertices {
      out.vertices.emplace_back(vertex->point[0], vertex->point[1], vertex->point[2]);
    }
  } else {
    out.degenerate = true;
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  return out;
}

}  // namespace

ConvexHull3 convex_hull_3d(const std::vector<Eigen::Vector3d>& points) {
  ConvexHull3 out;
  if (points.size() < 4) {
    out.degenerate = true;
    return out;
  }
  static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "xyz triples must be contiguous");
  // Q0 first (issue 18): no facet merging, ≈ 25 % faster on the workspace's blocks and the same
  // bits wherever no merge would have happened. Qhull stops with a precision error when an
  // unmerged facet goes wrong; then the default (merging) run decides, so a hull is never worse
  // than the default's.
  out = run_qhull(points, "qhull FA Qt Q0");
  if (out.degenerate) out = run_qhull(points, "qhull FA Qt");
  return out;
}

}  // namespace foldhand::model::inline geometry
