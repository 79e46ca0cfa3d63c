#include "model/geometry/convex_hull_3d.hpp"

#include <cstdio>
#include <memory>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace foldhand::model {

ConvexHull3 convex_hull_3d(const std::vector<Eigen::Vector3d>& points) {
  ConvexHull3 out;
  if (points.size() < 4) {
    out.degenerate = true;
    return out;
  }
  static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "xyz triples must be contiguous");
  // Qhull reports failures (flat input) on its error file; we turn them into `degenerate`.
  std::unique_ptr<FILE, int (*)(FILE*)> devnull(std::fopen("/dev/null", "w"), &std::fclose);
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, devnull.get());
  // FA: compute area and volume; Qt: triangulated output (robust facet merging not needed for
  // volume); the input array is not copied (ismalloc False) nor modified by these options.
  char options[] = "qhull FA Qt";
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

}  // namespace foldhand::model
