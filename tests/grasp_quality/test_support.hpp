#pragma once
// Contact layouts shared by the grasp-quality tests.
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "model/grasp/contact.hpp"

namespace foldhand::model::grasp::testing {

// n contacts evenly spaced on a circle of radius r in the z = 0 plane, starting on +x, normals
// pointing at the circle's centre (the origin).
inline ContactSet circle_contacts(int n, double r) {
  ContactSet cs;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    const Eigen::Vector3d p(r * std::cos(a), r * std::sin(a), 0.0);
    cs.push_back({p, -p.normalized()});
  }
  return cs;
}

// A fixed, asymmetric contact set on a roughly spherical object of radius ~3 cm, normals tilted
// from the inward radial direction so that the lever arms are not parallel to them.
inline ContactSet generic_contacts() {
  return {
      {Eigen::Vector3d(0.031, 0.004, -0.002), Eigen::Vector3d(-1.0, 0.15, 0.1).normalized()},
      {Eigen::Vector3d(-0.013, 0.027, 0.006), Eigen::Vector3d(0.45, -0.85, -0.1).normalized()},
      {Eigen::Vector3d(-0.017, -0.025, -0.004), Eigen::Vector3d(0.5, 0.8, 0.2).normalized()},
  };
}

inline ContactSet random_contacts(std::mt19937_64& rng, int n, double scale) {
  std::normal_distribution<double> g(0.0, 1.0);
  ContactSet cs;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p(scale * g(rng), scale * g(rng), scale * g(rng));
    Eigen::Vector3d nrm(g(rng), g(rng), g(rng));
    cs.push_back({p, nrm.normalized()});
  }
  return cs;
}

inline Eigen::Matrix3d random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  return q.normalized().toRotationMatrix();
}

}  // namespace foldhand::model::grasp::testing
