#pragma once
// FingerChain: the constant part of one finger's serial chain on the fan palm (Eq. 1), extracted
// once from a Hand so that the hot loop touches only fixed-size data.
//
// A point of the finger in the palm base frame b_h:
//   p = Rz(−side·φ) · ( m + M · R_axis(β) · p_f(θ) )
// with φ the metacarpal frame's abduction, (m, M) the finger mount, β the compliant base angle and
// p_f the planar flexion chain in the finger base frame (y–z plane, joints about +x).
#include <Eigen/Core>
#include <array>
#include <string>

#include "model/hand/hand.hpp"

namespace foldhand::model::inline kinematics {

inline constexpr int kMaxPhalanges = 4;

struct FingerChain {
  std::string name;
  int frame = -1;  // index in Hand::palm.frames
  int side = 0;    // the frame's side
  Eigen::Vector3d mount_position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d mount_rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d base_axis = Eigen::Vector3d::UnitZ();
  double base_min = 0, base_max = 0;
  int n = 0;  // phalanges (= flexion joints)
  std::array<double, kMaxPhalanges> length{};
  std::array<double, kMaxPhalanges> thickness{};
  std::array<double, kMaxPhalanges> contact_at{};
  std::array<double, kMaxPhalanges> joint_min{};
  std::array<double, kMaxPhalanges> joint_max{};

  // Joint-vector layout used by every kinematic function: q = [φ, β, θ_1 … θ_n].
  int dofs() const { return n + 2; }
};

// Throws std::invalid_argument if the finger has more than kMaxPhalanges phalanges or refers to
// a missing frame (the hand loader validates this first).
FingerChain make_finger_chain(const Hand& hand, int finger);

}  // namespace foldhand::model::inline kinematics
