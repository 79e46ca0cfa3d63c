#include "model/statics/finger_statics.hpp"

#include <Eigen/LU>

#include "model/kinematics/jacobian.hpp"
#include "model/statics/dorsal_spring.hpp"

namespace foldhand::model {

FingerStatics finger_statics(const Finger& finger, const FingerChain& chain, const double* q,
                             const FingerPose<double>& pose, double tendon_tension_n,
                             double min_force_n) {
  FingerStatics s;
  const int n = chain.n;
  s.n = n;
  Eigen::Matrix<double, kMaxPhalanges, kMaxPhalanges> jc =
      Eigen::Matrix<double, kMaxPhalanges, kMaxPhalanges>::Zero();
  Eigen::Matrix<double, kMaxPhalanges, 1> tau = Eigen::Matrix<double, kMaxPhalanges, 1>::Zero();
  // One Jet pass gives every contact's Jacobian (autodiff through finger_pose).
  std::array<ChainJet, kMaxDofs> qj;
  for (int i = 0; i < kMaxDofs; ++i) qj[i] = ChainJet(i < chain.dofs() ? q[i] : 0.0, i);
  const FingerPose<ChainJet> pj = finger_pose(chain, qj.data());
  for (int k = 0; k < n; ++k) {
    const Phalanx& p = finger.phalanges[static_cast<size_t>(k)];
    tau(k) = tendon_tension_n * p.tendon_moment_arm_m + dorsal_spring_torque(p.dorsal, q[2 + k]);
    s.joint_torque[k] = tau(k);
    // Row k of J_c: n_kᵀ ∂c_k/∂θ_j, flexion columns only.
    for (int col = 0; col < n; ++col) {
      double v = 0;
      for (int r = 0; r < 3; ++r) v += pose.contact_normal[k][r] * pj.contact[k][r].v[2 + col];
      jc(k, col) = v;
    }
  }
  // J_c is lower triangular (contact k moves with joints 1…k only): solve J_cᵀ f = τ.
  const auto jt = jc.topLeftCorner(n, n).transpose();
  const double det = jt.determinant();
  if (!(std::abs(det) > 1e-18)) {
    s.solvable = false;
    return s;
  }
  const Eigen::VectorXd f = jt.partialPivLu().solve(tau.head(n));
  for (int k = 0; k < n; ++k) {
    s.contact_force[k] = f(k);
    s.in_contact[k] = f(k) > min_force_n;
  }
  const double beta0 = finger.base.spring.unloaded_angle_rad;
  s.base_torque = -finger.base.spring.rate_nm_per_rad * (q[1] - beta0);
  return s;
}

std::array<double, kMaxPhalanges> base_torque_distribution(const FingerPose<double>& pose,
                                                           const FingerStatics& statics,
                                                           const Eigen::Vector3d& center) {
  std::array<double, kMaxPhalanges> lambda{};
  double total = 0;
  for (int k = 0; k < statics.n; ++k) {
    if (!statics.in_contact[k]) continue;
    const Eigen::Vector3d force = statics.contact_force[k] * pose.contact_normal[k];
    lambda[k] = force.cross(pose.contact[k] - center).norm();
    total += lambda[k];
  }
  for (int k = 0; k < statics.n; ++k) lambda[k] = total > 0 ? lambda[k] / total : 0.0;
  return lambda;
}

}  // namespace foldhand::model
