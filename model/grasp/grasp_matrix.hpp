#pragma once
// The grasp matrix G of Eq. 6 (Sec. III.B), in metres.
//
// For contacts c_1..c_N and object centre o, G ∈ R^{6×3N} maps the stacked contact forces to the
// object wrench [f; τ] about o:
//
//     G = [ G_1 … G_N ],   G_i = [ I₃        ]
//                                [ S(c_i − o) ]
//
// S(r) the skew matrix with S(r)·f = r × f. This is SynGrasp's SGgraspMatrix convention (hard
// finger contacts, forces expressed in the world frame), and the paper's R̂_{i,n} = τ̃ F̃⁺ is S(c − o)
// whenever the torques are consistent with the forces (MODEL-NOTES §2). Positions are in metres,
// so the torque rows carry lever arms of a few centimetres: that is the scale at which the paper's
// Table I magnitudes (MSSV ≈ 0.02–0.08) arise. The contact normals do not enter G.
//
// Everything here is templated on the scalar T (double, ceres::Jet) with fixed-size blocks. The
// metrics only need the 6×6 Gram matrix G Gᵀ, which `grasp_gram` accumulates in O(N) without
// forming G:
//
//     G Gᵀ = Σ_i G_i G_iᵀ = [ N·I₃     −S(s) ],   s = Σ r_i,   M = Σ (|r_i|² I₃ − r_i r_iᵀ),
//                           [ S(s)       M   ]    r_i = c_i − o,
//
// because S(r)ᵀ = −S(r) and −S(r)² = |r|² I − r rᵀ. With o at the contact centroid s = 0 and the
// force and torque blocks decouple; M is then the inertia tensor of unit point masses at the
// contacts.
#include <Eigen/Core>
#include <span>
#include <vector>

#include "model/grasp/contact.hpp"

namespace foldhand::model::grasp {

template <typename T>
using Matrix6 = Eigen::Matrix<T, 6, 6>;
template <typename T>
using GraspMatrixT = Eigen::Matrix<T, 6, Eigen::Dynamic>;
using GraspMatrix = GraspMatrixT<double>;

// S(v) with S(v)·w = v × w.
template <typename T>
Eigen::Matrix<T, 3, 3> skew(const Vector3<T>& v) {
  Eigen::Matrix<T, 3, 3> s;
  s << T(0), -v.z(), v.y(),  //
      v.z(), T(0), -v.x(),   //
      -v.y(), v.x(), T(0);
  return s;
}

// One contact's block G_i = [I₃; S(c − o)] (Eq. 6).
template <typename T>
Eigen::Matrix<T, 6, 3> grasp_matrix_block(const Vector3<T>& contact, const Vector3<T>& center) {
  Eigen::Matrix<T, 6, 3> b;
  b.template topRows<3>().setIdentity();
  b.template bottomRows<3>() = skew<T>(contact - center);
  return b;
}

// G ∈ R^{6×3N} for the contact positions (metres) about `center` (Eq. 6).
template <typename T>
GraspMatrixT<T> grasp_matrix(std::span<const Vector3<T>> positions, const Vector3<T>& center) {
  GraspMatrixT<T> g(6, 3 * static_cast<Eigen::Index>(positions.size()));
  for (std::size_t i = 0; i < positions.size(); ++i)
    g.template middleCols<3>(3 * static_cast<Eigen::Index>(i)) =
        grasp_matrix_block<T>(positions[i], center);
  return g;
}

// G Gᵀ accumulated in O(N) from the closed form in the file comment (no 6×3N matrix is formed).
template <typename T>
Matrix6<T> grasp_gram(std::span<const Vector3<T>> positions, const Vector3<T>& center) {
  Vector3<T> s = Vector3<T>::Zero();
  Eigen::Matrix<T, 3, 3> m = Eigen::Matrix<T, 3, 3>::Zero();
  for (const Vector3<T>& c : positions) {
    const Vector3<T> r = c - center;
    s += r;
    m -= r * r.transpose();
    m.diagonal().array() += r.squaredNorm();
  }
  Matrix6<T> gg;
  gg.template topLeftCorner<3, 3>() =
      Eigen::Matrix<T, 3, 3>::Identity() * T(static_cast<double>(positions.size()));
  gg.template bottomLeftCorner<3, 3>() = skew<T>(s);
  gg.template topRightCorner<3, 3>() = -skew<T>(s);
  gg.template bottomRightCorner<3, 3>() = m;
  return gg;
}

// Double fast path on a contact set (the normals are not used by G).
GraspMatrix grasp_matrix(const ContactSet& contacts, const Eigen::Vector3d& center);
Matrix6<double> grasp_gram(const ContactSet& contacts, const Eigen::Vector3d& center);

// Positions of a contact set, e.g. to cast them to a Jet type.
std::vector<Eigen::Vector3d> contact_positions(const ContactSet& contacts);

}  // namespace foldhand::model::grasp
