#pragma once
// One Qhull run through the reentrant C API (libqhull_r, so one hull per thread is safe), freed
// when it goes out of scope: the set-up every hull in model/geometry shares. Qhull reports its
// failures (flat input, precision) on its error file, here /dev/null; ok() says whether it built
// a hull. Read the result through qh() with Qhull's own macros (FORALLfacets, FORALLvertices),
// which expect a variable `qh`: `qhT* qh = run.qh();`.
#include <Eigen/Core>
#include <cstdio>
#include <memory>
#include <vector>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace foldhand::model::inline geometry {

class QhullRun {
 public:
  // `options` as on Qhull's command line ("qhull FA Qt"). The points are read in place, as
  // contiguous xyz triples: not copied (ismalloc False), and not modified by the options used in
  // this project. At least one point.
  QhullRun(const std::vector<Eigen::Vector3d>& points, const char* options)
      : devnull_(std::fopen("/dev/null", "w"), &std::fclose) {
    static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "xyz triples must be contiguous");
    qh_zero(&qh_, devnull_.get());
    std::snprintf(options_, sizeof options_, "%s", options);
    code_ = qh_new_qhull(&qh_, 3, static_cast<int>(points.size()),
                         const_cast<coordT*>(points.front().data()), False, options_, nullptr,
                         devnull_.get());
  }
  ~QhullRun() {
    qh_freeqhull(&qh_, !qh_ALL);
    int curlong = 0, totlong = 0;
    qh_memfreeshort(&qh_, &curlong, &totlong);
  }
  QhullRun(const QhullRun&) = delete;
  QhullRun& operator=(const QhullRun&) = delete;

  bool ok() const { return code_ == 0; }
  qhT* qh() { return &qh_; }

 private:
  std::unique_ptr<FILE, int (*)(FILE*)> devnull_;
  qhT qh_;
  char options_[64];
  int code_ = -1;
};

}  // namespace foldhand::model::inline geometry
