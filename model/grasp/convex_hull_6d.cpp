#include "model/grasp/convex_hull_6d.hpp"

#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace foldhand::model::grasp {
namespace {

// Qhull writes diagnostics to the errfile it is given and falls back to stderr when given null, so
// every thread keeps one sink open on /dev/null (or an anonymous temporary if that fails).
struct NullSink {
  std::FILE* file = nullptr;
  NullSink() {
    file = std::fopen("/dev/null", "w");
    if (!file) file = std::tmpfile();
  }
  ~NullSink() {
    if (file) std::fclose(file);
  }
};

std::FILE* null_sink() {
  thread_local NullSink sink;
  return sink.file;
}

}  // namespace

const char* to_string(HullStatus status) {
  switch (status) {
    case HullStatus::kOk:
      return "ok";
    case HullStatus::kDegenerate:
      return "degenerate";
    case HullStatus::kQhullError:
      return "qhull_error";
  }
  return "unknown";
}

OriginHullDistance origin_to_hull_6d(const Eigen::Matrix<double, 6, Eigen::Dynamic>& points,
                                     double inside_tolerance) {
  OriginHullDistance out;
  const int n = static_cast<int>(points.cols());
  if (n < 7) return out;  // a 6-simplex needs 7 affinely independent points
  std::FILE* sink = null_sink();
  if (!sink) {
    // Without a sink Qhull would write to stderr; report rather than spam.
    out.status = HullStatus::kQhullError;
    return out;
  }

  // Pass 1 without pre-merging ("Q0": ~3× faster on friction-cone wrench sets, where many points
  // are coplanar); Qhull stops with an error rather than return a wrong hull when that meets a
  // precision problem, and then pass 2 repeats with exact pre-merges ("Qx", Qhull's default in
  // 5-D and up). Flat input is final at once. "Qt" (triangulated output) is not used: it doubles
  // the cost and does not change the facet hyperplanes.
  static constexpr const char* kPasses[] = {"qhull Q0", "qhull Qx"};
  for (const char* pass : kPasses) {
    // Qhull keeps pointers into the coordinate array until qh_freeqhull: give it a private copy.
    std::vector<coordT> coords(points.data(), points.data() + points.size());
    auto qh_storage = std::make_unique<qhT>();
    qhT* qh = qh_storage.get();
    qh_zero(qh, sink);
    std::string options(pass);
    const int exit_code =
        qh_new_qhull(qh, 6, n, coords.data(), False, options.data(), nullptr, sink);
    out = OriginHullDistance{};
    out.qhull_exit_code = exit_code;
    if (exit_code == 0) {
      out.status = HullStatus::kOk;
      double min_distance = std::numeric_limits<double>::infinity();
      int facets = 0;
      facetT* facet;
      FORALLfacets {
        // Qhull's hyperplane: normal·x + offset = 0 with a unit outward normal, inner points have
        // normal·x + offset < 0; the origin's signed distance inside is therefore −offset.
        const double d = -facet->offset;
        if (d < min_distance) min_distance = d;
        ++facets;
      }
      out.facets = facets;
      out.signed_distance = facets > 0 ? min_distance : 0.0;
      out.origin_strictly_inside = facets > 0 && out.signed_distance > inside_tolerance;
      if (facets == 0) out.status = HullStatus::kQhullError;
    } else if (exit_code == qh_ERRsingular) {
      out.status = HullStatus::kDegenerate;
    } else {
      out.status = HullStatus::kQhullError;
    }
    qh_freeqhull(qh, !qh_ALL);
    int curlong = 0, totlong = 0;
    qh_memfreeshort(qh, &curlong, &totlong);
    if (out.status != HullStatus::kQhullError) break;
  }
  return out;
}

}  // namespace foldhand::model::grasp
