#pragma once
// The fingertip Jacobian in closed form (issue 18, aim 2): the Jet version
// (jacobian.hpp: fingertip_jacobian) carries kMaxDofs = 6 derivative slots through every
// operation and Eigen copies of them; this one costs the fingertip's own sin/cos pairs and a few
// products. The Jet version stays the test oracle (tests/model/jacobian_test.cpp, 1e-12).
//
// With the fingertip p = Rz(−side·φ) · (m + M · R_k(β) · p_f(θ)) (finger_chain.hpp, Eq. 1) and the
// planar flexion chain p_f = (0, Σ l_k cos Θ_k, Σ l_k sin Θ_k), Θ_k = θ_1 + … + θ_k:
//   ∂p_f/∂θ_j = (0, −Z_j, Y_j),  Y_j = Σ_{k≥j} l_k cos Θ_k,  Z_j = Σ_{k≥j} l_k sin Θ_k
//   (every phalanx from j on turns about joint j's x axis);
//   ∂/∂β (R_k(β) v) = k × (R_k(β) v), so ∂p/∂β = Rz · ((M k) × (M R_k(β) p_f));
//   ∂/∂φ Rz(−side·φ) v = −side · e_z × (Rz v), so ∂p/∂φ = side · (p_y, −p_x, 0) (0 on the
//   middle frame, side 0).
// R_k(β) p_f = y·R_k e_y + z·R_k e_z needs only two Rodrigues rotations, shared by the position
// and every flexion column.
#include <Eigen/Core>
#include <cmath>

#include "model/kinematics/finger_chain.hpp"
#include "model/kinematics/jacobian.hpp"

namespace foldhand::model::inline kinematics {

// Fingertip position and d(fingertip)/dq (columns beyond dofs() zero), q = [φ, β, θ_1 … θ_n].
inline void fingertip_position_jacobian(const FingerChain& chain, const double* q,
                                        Eigen::Vector3d& tip, PointJacobian& jac) {
  const int n = chain.n;
  // Flexion: cumulative angles, their sin/cos, and suffix sums Y_j, Z_j (from the tip inwards).
  std::array<double, kMaxPhalanges> c{}, s{};
  double theta = 0;
  for (int k = 0; k < n; ++k) {
    theta += q[2 + k];
    c[static_cast<size_t>(k)] = chain.length[static_cast<size_t>(k)] * std::cos(theta);
    s[static_cast<size_t>(k)] = chain.length[static_cast<size_t>(k)] * std::sin(theta);
  }
  std::array<double, kMaxPhalanges> Y{}, Z{};
  double ysum = 0, zsum = 0;
  for (int k = n - 1; k >= 0; --k) {
    ysum += c[static_cast<size_t>(k)];
    zsum += s[static_cast<size_t>(k)];
    Y[static_cast<size_t>(k)] = ysum;
    Z[static_cast<size_t>(k)] = zsum;
  }
  // Compliant base: R_k(β) e_y and R_k(β) e_z by Rodrigues, then the mount rotation.
  const Eigen::Vector3d& k = chain.base_axis;
  const double cb = std::cos(q[1]), sb = std::sin(q[1]), vb = 1 - cb;
  const Eigen::Vector3d ry(k.x() * k.y() * vb - k.z() * sb, cb + k.y() * k.y() * vb,
                           k.y() * k.z() * vb + k.x() * sb);
  const Eigen::Vector3d rz(k.x() * k.z() * vb + k.y() * sb, k.y() * k.z() * vb - k.x() * sb,
                           cb + k.z() * k.z() * vb);
  const Eigen::Matrix3d& M = chain.mount_rotation;
  const Eigen::Vector3d a = M * ry, b = M * rz;  // phalanx y and z axes at Θ = 0, mount frame
  const Eigen::Vector3d w = M * k;               // base axis, mount frame
  const Eigen::Vector3d flex = ysum * a + zsum * b;
  const Eigen::Vector3d pm = chain.mount_position + flex;
  const Eigen::Vector3d dbeta = w.cross(flex);
  // Palm: Rz(−side·φ) on the position and every column.
  double cp = 1, sp = 0;
  if (chain.side != 0) {
    const double ang = chain.side * q[0];
    cp = std::cos(ang);
    sp = std::sin(ang);
  }
  auto palm = [&](const Eigen::Vector3d& v) {
    return Eigen::Vector3d(cp * v.x() + sp * v.y(), -sp * v.x() + cp * v.y(), v.z());
  };
  tip = palm(pm);
  jac.setZero();
  if (chain.side != 0) jac.col(0) = Eigen::Vector3d(chain.side * tip.y(), -chain.side * tip.x(), 0);
  jac.col(1) = palm(dbeta);
  const Eigen::Vector3d pa = palm(a), pb = palm(b);
  for (int j = 0; j < n; ++j)
    jac.col(2 + j) = Y[static_cast<size_t>(j)] * pb - Z[static_cast<size_t>(j)] * pa;
}

// d(fingertip)/dq in closed form: the same matrix as fingertip_jacobian (jacobian.hpp).
inline PointJacobian fingertip_jacobian_analytic(const FingerChain& chain, const double* q) {
  Eigen::Vector3d tip;
  PointJacobian jac;
  fingertip_position_jacobian(chain, q, tip, jac);
  return jac;
}

}  // namespace foldhand::model::inline kinematics
