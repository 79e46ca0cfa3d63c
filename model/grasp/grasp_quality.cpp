#include "model/grasp/grasp_quality.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>

namespace foldhand::model::grasp {

double volume_measure(std::span<const Eigen::Vector3d> positions) {
  const std::size_t n = positions.size();
  if (n < 3) return 0.0;  // rank(G) ≤ 5 with one or two contacts: det(G Gᵀ) = 0 exactly
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& c : positions) mean += c;
  mean /= static_cast<double>(n);
  // QR of A = [S(q_1); …; S(q_N)] folded in one 3×3 block at a time: R ← qr([R; S(q_i)]).R keeps
  // RᵀR = Σ S(q_i)ᵀ S(q_i) = J with fixed-size storage.
  Eigen::Matrix3d r = Eigen::Matrix3d::Zero();
  Eigen::Matrix<double, 6, 3> stacked;
  Eigen::HouseholderQR<Eigen::Matrix<double, 6, 3>> qr;
  for (const Eigen::Vector3d& c : positions) {
    stacked.topRows<3>() = r;
    stacked.bottomRows<3>() = skew<double>(c - mean);
    qr.compute(stacked);
    r = qr.matrixQR().topRows<3>().triangularView<Eigen::Upper>();
  }
  const double nd = static_cast<double>(n);
  return nd * std::sqrt(nd) * std::abs(r(0, 0) * r(1, 1) * r(2, 2));
}

double volume_measure(const ContactSet& contacts) {
  const std::vector<Eigen::Vector3d> p = contact_positions(contacts);
  return volume_measure(std::span<const Eigen::Vector3d>(p));
}

GraspMatrixMetrics grasp_matrix_metrics(const ContactSet& contacts, const Eigen::Vector3d& center) {
  GraspMatrixMetrics m;
  if (contacts.empty()) return m;
  m.singular_values = singular_values_from_gram<double>(grasp_gram(contacts, center));
  m.ssv = m.singular_values(0);
  m.isotropy = m.singular_values(5) > 0 ? m.ssv / m.singular_values(5) : 0.0;
  m.vm = volume_measure(contacts);
  return m;
}

}  // namespace foldhand::model::grasp
