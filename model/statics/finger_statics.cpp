#include "model/statics/finger_statics.hpp"

#include <cmath>

#include "model/statics/dorsal_spring.hpp"

namespace foldhand::model::inline statics {

DorsalContactAngles dorsal_contact_angles(const Finger& finger) {
  DorsalContactAngles out{};
  for (size_t k = 0; k < finger.phalanges.size() && k < out.size(); ++k)
    out[k] = dorsal_contact_angle(finger.phalanges[k].dorsal);
  return out;
}

FingerStatics finger_statics(const Finger& finger, const FingerChain& chain, const double* q,
                             const FingerPose<double>& pose, double tendon_tension_n,
                             double min_force_n) {
  return finger_statics(finger, chain, q, pose, dorsal_contact_angles(finger), tendon_tension_n,
                        min_force_n);
}

FingerStatics finger_statics(const Finger& finger, const FingerChain& chain, const double* q,
                             const FingerPose<double>& pose, const DorsalContactAngles& gamma_c,
                             double tendon_tension_n, double min_force_n) {
  FingerStatics s;
  const int n = chain.n;
  s.n = n;
  // J_c(k, j) = n_k · ∂c_k/∂θ_j = n_k · (x × (c_k − J_j)) for j ≤ k, 0 for j > k: every flexion
  // joint turns about the same axis x (the finger base frame's, rotated with the phalanges), and
  // the triple product n_k · (x × d) = d · (n_k × x) = y_k · d with y_k the phalanx direction
  // (x, y, z right-handed). So the Jacobian is read off the pose in double — the same numbers the
  // former one-pass ceres::Jet autodiff through finger_pose produced, up to rounding, at a
  // fraction of the cost (this runs for every finger of every sampled posture of Table I).
  // J_c is lower triangular (contact k moves with joints 1…k only), so J_cᵀ f = τ is solved by
  // back substitution from the distal phalanx: f_k = (τ_k − Σ_{m>k} J_c(m,k) f_m) / J_c(k,k).
  std::array<std::array<double, kMaxPhalanges>, kMaxPhalanges> jc{};  // jc[k][j]
  std::array<double, kMaxPhalanges> tau{};
  double det = 1;
  for (int k = 0; k < n; ++k) {
    const Phalanx& p = finger.phalanges[static_cast<size_t>(k)];
    tau[k] = tendon_tension_n * p.tendon_moment_arm_m +
             dorsal_spring_torque(p.dorsal, q[2 + k], gamma_c[static_cast<size_t>(k)]);
    s.joint_torque[k] = tau[k];
    const Eigen::Vector3d along = pose.rotation[k].col(1);
    for (int j = 0; j <= k; ++j) jc[k][j] = along.dot(pose.contact[k] - pose.joint[j]);
    det *= jc[k][k];
  }
  // det(J_c) is the product of the diagonal (the LU determinant the former check used).
  if (!(std::abs(det) > 1e-18)) {
    s.solvable = false;
    return s;
  }
  for (int k = n - 1; k >= 0; --k) {
    double r = tau[k];
    for (int m = k + 1; m < n; ++m) r -= jc[m][k] * s.contact_force[m];
    s.contact_force[k] = r / jc[k][k];
  }
  for (int k = 0; k < n; ++k) s.in_contact[k] = s.contact_force[k] > min_force_n;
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

}  // namespace foldhand::model::inline statics
