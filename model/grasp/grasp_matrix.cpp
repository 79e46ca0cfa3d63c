#include "model/grasp/grasp_matrix.hpp"

namespace foldhand::model::grasp {

GraspMatrix grasp_matrix(const ContactSet& contacts, const Eigen::Vector3d& center) {
  GraspMatrix g(6, 3 * static_cast<Eigen::Index>(contacts.size()));
  for (std::size_t i = 0; i < contacts.size(); ++i)
    g.middleCols<3>(3 * static_cast<Eigen::Index>(i)) =
        grasp_matrix_block<double>(contacts[i].position_m, center);
  return g;
}

Matrix6<double> grasp_gram(const ContactSet& contacts, const Eigen::Vector3d& center) {
  // Same closed form as the template, reading the positions in place.
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (const Contact& c : contacts) {
    const Eigen::Vector3d r = c.position_m - center;
    s += r;
    m.noalias() -= r * r.transpose();
    m.diagonal().array() += r.squaredNorm();
  }
  Matrix6<double> gg;
  gg.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() * static_cast<double>(contacts.size());
  gg.bottomLeftCorner<3, 3>() = skew<double>(s);
  gg.topRightCorner<3, 3>() = -skew<double>(s);
  gg.bottomRightCorner<3, 3>() = m;
  return gg;
}

std::vector<Eigen::Vector3d> contact_positions(const ContactSet& contacts) {
  std::vector<Eigen::Vector3d> p;
  p.reserve(contacts.size());
  for (const Contact& c : contacts) p.push_back(c.position_m);
  return p;
}

}  // namespace foldhand::model::grasp
