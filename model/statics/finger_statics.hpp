#pragma once
// Statics of one underactuated tendon-driven finger (Sec. III.A; MODEL-NOTES §2): with every
// phalanx touching the object, the normal contact forces f follow from virtual work,
//   J_cᵀ f = τ,   τ_j = T·r_j + τ_dorsal,j(θ_j)      (J_c: contact normal Jacobian, n × n)
// with T the flexor tendon tension, r_j its moment arm at joint j and τ_dorsal the extension
// spring's torque (Eq. 3). A negative f_k means phalanx k cannot stay in contact (ejection): its
// contact state c_k is 0. The compliant base is a torsion spring: τ_base = −k (β − β0).
#include <array>

#include "model/hand/hand.hpp"
#include "model/kinematics/forward_kinematics.hpp"

namespace foldhand::model::inline statics {

struct FingerStatics {
  int n = 0;
  std::array<double, kMaxPhalanges> joint_torque{};   // τ (N·m)
  std::array<double, kMaxPhalanges> contact_force{};  // f (N), normal, positive pushing the object
  std::array<bool, kMaxPhalanges> in_contact{};       // c_k = f_k > threshold
  double base_torque = 0;                             // τ_base (N·m) about the base axis
  bool solvable = true;                               // J_c was invertible
};

// `pose` must be finger_pose(chain, q). Forces below `min_force_n` count as no contact.
FingerStatics finger_statics(const Finger& finger, const FingerChain& chain, const double* q,
                             const FingerPose<double>& pose, double tendon_tension_n,
                             double min_force_n = 1e-6);

// γ_c of each phalanx's dorsal spring (dorsal_spring.hpp: two acos each, constant for a finger).
using DorsalContactAngles = std::array<double, kMaxPhalanges>;
DorsalContactAngles dorsal_contact_angles(const Finger& finger);

// The same statics with the contact angles computed once per finger by the caller (the grasp
// analysis' posture loop): the same operations, so the same doubles.
FingerStatics finger_statics(const Finger& finger, const FingerChain& chain, const double* q,
                             const FingerPose<double>& pose, const DorsalContactAngles& gamma_c,
                             double tendon_tension_n, double min_force_n = 1e-6);

// Distribution of the base-spring torque over the contacts (Sec. III.A):
//   λ_n = ‖F_n × R_n‖ / Σ_j ‖F_j × R_j‖, R_n = contact − object centre.
// Returns zeros where no contact carries a moment.
std::array<double, kMaxPhalanges> base_torque_distribution(const FingerPose<double>& pose,
                                                           const FingerStatics& statics,
                                                           const Eigen::Vector3d& center);

}  // namespace foldhand::model::inline statics
