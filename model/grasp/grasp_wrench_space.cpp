#include "model/grasp/grasp_wrench_space.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace foldhand::model::grasp {

double resolve_torque_length(const ContactSet& contacts, const Eigen::Vector3d& center,
                             const WrenchSpaceOptions& options) {
  if (options.torque_length_m > 0) return options.torque_length_m;
  double r = 0;
  for (const Contact& c : contacts) r = std::max(r, (c.position_m - center).norm());
  return r > 0 ? r : 1.0;
}

Eigen::Matrix<double, 6, Eigen::Dynamic> primitive_wrenches(const ContactSet& contacts,
                                                            const Eigen::Vector3d& center,
                                                            const WrenchSpaceOptions& options) {
  if (!(options.mu >= 0) || !std::isfinite(options.mu))
    throw std::invalid_argument("friction coefficient mu must be finite and >= 0, got " +
                                std::to_string(options.mu));
  if (options.cone_edges < 3)
    throw std::invalid_argument("a friction cone needs at least 3 edges, got " +
                                std::to_string(options.cone_edges));
  const bool frictionless = options.mu == 0;
  const int k = frictionless ? 1 : options.cone_edges;
  const double length = resolve_torque_length(contacts, center, options);
  Eigen::Matrix<double, 6, Eigen::Dynamic> w(6, static_cast<Eigen::Index>(contacts.size()) * k);
  Eigen::Index col = 0;
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Contact& c = contacts[i];
    const double nn = c.normal.norm();
    if (!(nn > 1e-12) || !std::isfinite(nn))
      throw std::invalid_argument("contact " + std::to_string(i) +
                                  " has a zero or non-finite normal");
    const Eigen::Vector3d n = c.normal / nn;
    const Eigen::Vector3d r = c.position_m - center;
    Eigen::Vector3d t = r - r.dot(n) * n;
    // "Nearly parallel": the tangential lever arm is below 1e-9 of the lever arm (or of 1 m).
    if (t.norm() <= 1e-9 * std::max(r.norm(), 1e-3))
      t = n.unitOrthogonal();
    else
      t.normalize();
    const Eigen::Vector3d b = n.cross(t);
    for (int e = 0; e < k; ++e) {
      const double theta = 2.0 * std::numbers::pi * e / k;
      const Eigen::Vector3d f =
          frictionless
              ? n
              : Eigen::Vector3d(n + options.mu * (std::cos(theta) * t + std::sin(theta) * b));
      w.col(col).head<3>() = f;
      w.col(col).tail<3>() = r.cross(f) / length;
      ++col;
    }
  }
  return w;
}

FerrariCanny ferrari_canny(const ContactSet& contacts, const Eigen::Vector3d& center,
                           const WrenchSpaceOptions& options) {
  FerrariCanny out;
  out.torque_length_m = resolve_torque_length(contacts, center, options);
  const Eigen::Matrix<double, 6, Eigen::Dynamic> w = primitive_wrenches(contacts, center, options);
  const double scale = w.cols() > 0 ? w.colwise().norm().maxCoeff() : 0.0;
  const OriginHullDistance h = origin_to_hull_6d(w, 1e-9 * scale);
  out.hull_status = h.status;
  out.hull_facets = h.facets;
  out.force_closure = h.origin_strictly_inside;
  out.epsilon = out.force_closure ? h.signed_distance : 0.0;
  return out;
}

}  // namespace foldhand::model::grasp
