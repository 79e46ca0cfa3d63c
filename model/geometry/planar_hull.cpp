#include "model/geometry/planar_hull.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace foldhand::model::inline geometry {

std::vector<Eigen::Vector3d> planar_hull_points(const std::vector<Eigen::Vector3d>& points,
                                                double rel_tol) {
  if (points.size() < 3) return points;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : points) c += p;
  c /= static_cast<double>(points.size());
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  double extent = 0;
  for (const auto& p : points) {
    const Eigen::Vector3d d = p - c;
    m.noalias() += d * d.transpose();
    extent = std::max(extent, d.norm());
  }
  if (extent == 0) return {points.front()};
  // Eigenvalues ascending: the first eigenvector is the plane's normal, the other two span it.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(m);
  const Eigen::Vector3d n = es.eigenvectors().col(0);
  const Eigen::Vector3d u = es.eigenvectors().col(2), v = es.eigenvectors().col(1);
  for (const auto& p : points)
    if (std::abs(n.dot(p - c)) > rel_tol * extent) return points;

  std::vector<Eigen::Vector2d> q(points.size());
  for (size_t i = 0; i < points.size(); ++i) q[i] = {u.dot(points[i] - c), v.dot(points[i] - c)};
  std::vector<size_t> idx(points.size());
  std::iota(idx.begin(), idx.end(), size_t{0});
  std::sort(idx.begin(), idx.end(), [&](size_t a, size_t b) {
    return q[a].x() < q[b].x() || (q[a].x() == q[b].x() && q[a].y() < q[b].y());
  });
  // Twice the signed area of (o, a, b): > 0 for a left turn.
  auto cross = [&](size_t o, size_t a, size_t b) {
    const Eigen::Vector2d oa = q[a] - q[o], ob = q[b] - q[o];
    return oa.x() * ob.y() - oa.y() * ob.x();
  };
  std::vector<size_t> hull(2 * idx.size());
  size_t k = 0;
  for (size_t i : idx) {  // lower chain
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], i) <= 0) --k;
    hull[k++] = i;
  }
  for (size_t j = idx.size() - 1, lo = k + 1; j-- > 0;) {  // upper chain
    const size_t i = idx[j];
    while (k >= lo && cross(hull[k - 2], hull[k - 1], i) <= 0) --k;
    hull[k++] = i;
  }
  if (k > 1) --k;  // the last point is the first
  std::vector<Eigen::Vector3d> out;
  out.reserve(k);
  for (size_t i = 0; i < k; ++i) out.push_back(points[hull[i]]);
  // All points equal in the plane's coordinates (rounding) leave one point twice.
  if (out.size() == 2 && out[0] == out[1]) out.pop_back();
  return out;
}

}  // namespace foldhand::model::inline geometry
