#pragma once
// Random point clouds for the hull tests (tests/model/hull_prefilter_test.cpp,
// star_interior_test.cpp): workspace-sized (0.05 m) and off the origin, like fingertip samples.
#include <Eigen/Core>
#include <random>
#include <vector>

namespace foldhand::testing {

enum class Cloud { kBall, kBox, kGaussian, kFlat, kThinSlab };

// kBall: solid ball; kBox: cube; kGaussian: long tails; kFlat: on a tilted plane; kThinSlab:
// 3 × 1 × 0.01 (nearly flat and elongated).
inline std::vector<Eigen::Vector3d> point_cloud(Cloud kind, int n, std::mt19937& rng) {
  std::normal_distribution<double> nd(0, 1);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::Vector3d> p;
  while (static_cast<int>(p.size()) < n) {
    Eigen::Vector3d v(u(rng), u(rng), u(rng));
    if (kind == Cloud::kBall && v.norm() > 1) continue;
    if (kind == Cloud::kGaussian) v = Eigen::Vector3d(nd(rng), nd(rng), nd(rng));
    if (kind == Cloud::kFlat) v.z() = 0.3 * v.x() - 0.2 * v.y();
    if (kind == Cloud::kThinSlab) v = Eigen::Vector3d(3 * v.x(), v.y(), 0.01 * v.z());
    p.push_back(0.05 * v + Eigen::Vector3d(0.01, 0.1, 0.02));
  }
  return p;
}

}  // namespace foldhand::testing
