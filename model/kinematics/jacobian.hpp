#pragma once
// Jacobians of the chain by forward-mode automatic differentiation (ceres::Jet) through the same
// templated kinematics used in double: no hand-derived derivatives to drift out of date.
#include <ceres/jet.h>

#include <Eigen/Core>

#include "model/kinematics/forward_kinematics.hpp"

namespace foldhand::model::inline kinematics {

inline constexpr int kMaxDofs = kMaxPhalanges + 2;
using ChainJet = ceres::Jet<double, kMaxDofs>;
// 3 × dofs Jacobian (columns beyond dofs() are unused and zero).
using PointJacobian = Eigen::Matrix<double, 3, kMaxDofs>;

namespace detail {
inline std::array<ChainJet, kMaxDofs> seed_jets(const FingerChain& chain, const double* q) {
  std::array<ChainJet, kMaxDofs> qj;
  for (int i = 0; i < kMaxDofs; ++i) qj[i] = ChainJet(i < chain.dofs() ? q[i] : 0.0, i);
  return qj;
}
inline PointJacobian jet_jacobian(const Vec3<ChainJet>& p) {
  PointJacobian j;
  for (int r = 0; r < 3; ++r) j.row(r) = p[r].v.transpose();
  return j;
}
}  // namespace detail

// d(fingertip)/dq.
inline PointJacobian fingertip_jacobian(const FingerChain& chain, const double* q) {
  const auto qj = detail::seed_jets(chain, q);
  return detail::jet_jacobian(fingertip_position(chain, qj.data()));
}

// d(contact candidate k)/dq: the contact Jacobian J_c of the finger statics (J_cᵀ f = τ).
inline PointJacobian contact_jacobian(const FingerChain& chain, const double* q, int k) {
  const auto qj = detail::seed_jets(chain, q);
  return detail::jet_jacobian(finger_pose(chain, qj.data()).contact[k]);
}

}  // namespace foldhand::model::inline kinematics
