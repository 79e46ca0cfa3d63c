#include "model/geometry/convex_hull_3d.hpp"

#include "model/geometry/qhull_run.hpp"
#include "model/geometry/quickhull.hpp"

namespace foldhand::model::inline geometry {

namespace {

// FA: area and volume; Qt: triangulated output. A failed run (flat input, precision) is
// `degenerate`.
ConvexHull3 run_qhull(const std::vector<Eigen::Vector3d>& points, const char* opts) {
  ConvexHull3 out;
  QhullRun run(points, opts);
  if (!run.ok()) {
    out.degenerate = true;
    return out;
  }
  qhT* qh = run.qh();
  out.volume_m3 = qh->totvol;
  out.area_m2 = qh->totarea;
  vertexT* vertex;
  FORALLvertices {
    out.vertices.emplace_back(vertex->point[0], vertex->point[1], vertex->point[2]);
  }
  return out;
}

}  // namespace

ConvexHull3 qhull_hull_3d(const std::vector<Eigen::Vector3d>& points) {
  ConvexHull3 out;
  if (points.size() < 4) {
    out.degenerate = true;
    return out;
  }
  // Q0 first (issue 18): no facet merging, ≈ 25 % faster on the workspace's blocks and the same
  // bits wherever no merge would have happened. Qhull stops with a precision error when an
  // unmerged facet goes wrong; then the default (merging) run decides, so a hull is never worse
  // than the default's.
  out = run_qhull(points, "qhull FA Qt Q0");
  if (out.degenerate) out = run_qhull(points, "qhull FA Qt");
  return out;
}

ConvexHull3 convex_hull_3d(const std::vector<Eigen::Vector3d>& points) {
  ConvexHull3 out;
  if (points.size() < 4) {
    out.degenerate = true;
    return out;
  }
  // This project's Quickhull first (issue 18, aim 1: on all 2^18 points of a workspace block
  // 36 ms against Qhull's 114 ms, bench_model block_hull).
  // It refuses whatever it cannot decide consistently without merging facets (quickhull.hpp);
  // Qhull decides those.
  if (std::optional<HullMesh> mesh = quickhull(points, HullParts::kNoFacets)) {
    out.volume_m3 = mesh->volume_m3;
    out.area_m2 = mesh->area_m2;
    out.vertices.reserve(mesh->vertices.size());
    for (int i : mesh->vertices) out.vertices.push_back(points[static_cast<size_t>(i)]);
    return out;
  }
  return qhull_hull_3d(points);
}

}  // namespace foldhand::model::inline geometry
