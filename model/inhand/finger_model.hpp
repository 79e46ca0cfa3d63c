#pragma once
// The three fingers of the in-hand model (thumb, index, middle) as the equilibrium sees them:
// their chains and base springs (FingerModel), the inputs of one instant (Instant), the pad
// point, and the thumb's free closing path (Sec. III.A, Eq. 3).
#include <Eigen/Core>
#include <array>

#include "model/hand/hand.hpp"
#include "model/inhand/state_view.hpp"
#include "model/kinematics/finger_chain.hpp"
#include "model/kinematics/forward_kinematics.hpp"
#include "model/kinematics/jacobian.hpp"
#include "model/util/angle.hpp"

namespace foldhand::model::inhand {

// Everything the equilibrium of one instant needs that does not change within a solve.
struct FingerModel {
  const Finger* finger = nullptr;
  FingerChain chain;
  double k_beta = 0, beta0 = 0;
  double lever_m = 0.1;  // base-to-pad distance at the grasp: scales the base residual to N
};
using Fingers = std::array<FingerModel, kF>;

struct Instant {
  // Tendon length pulled in by each finger's servo (the thumb's: r_p·u). It constrains the
  // joints of an underactuated (not pinned) finger.
  std::array<double, kF> excursion{};
  std::array<double, kF> phi{};                               // metacarpal frame angles
  std::array<std::array<double, kMaxPhalanges>, kF> theta{};  // flexion
  std::array<Eigen::Vector3d, kF> anchor_body;                // a_i − o in the object frame
  Eigen::Matrix3d orientation = Eigen::Matrix3d::Identity();  // object frame at w = 0
  Eigen::Vector3d gravity_force = Eigen::Vector3d::Zero();    // m g ĝ
  // A pinned finger's joints and tension are held at pinned_theta / pinned_tension in the solve:
  // the thumb on its free closing path at the commanded excursion (InHandOptions::
  // thumb_on_free_path), index and middle at their position-controlled posture. A finger not
  // pinned is underactuated: J_cᵀ f = τ with its tendon length fixed by the servo.
  std::array<bool, kF> pinned{};
  std::array<std::array<double, kMaxPhalanges>, kF> pinned_theta{};
  std::array<double, kF> pinned_tension{};
};

// Fingertip pad: the distal phalanx's contact candidate (where the FlexiForce sensor sits).
template <typename T>
void pad(const FingerChain& c, const T* q, Vec3<T>& t, Vec3<T>& n) {
  const FingerPose<T> p = finger_pose(c, q);
  t = p.contact[c.n - 1];
  n = p.contact_normal[c.n - 1];
}

template <typename T>
std::array<T, kMaxDofs> joint_vector(const FingerChain& c, double phi, const T& beta,
                                     const std::array<double, kMaxPhalanges>& theta) {
  std::array<T, kMaxDofs> q{};
  q[0] = T(phi);
  q[1] = beta;
  for (int k = 0; k < c.n; ++k) q[2 + k] = T(theta[k]);
  for (int k = c.n + 2; k < kMaxDofs; ++k) q[k] = T(0);
  return q;
}

// Pad point and normal of a finger at frame angle φ, base angle β and flexion θ.
inline void pad_at(const FingerChain& c, double phi, double beta,
                   const std::array<double, kMaxPhalanges>& theta, Eigen::Vector3d& t,
                   Eigen::Vector3d& n) {
  const auto q = joint_vector(c, phi, beta, theta);
  pad(c, q.data(), t, n);
}

// Base axis and a point on it, in the palm base frame, for a frame angle φ (item 3).
void base_axis(const FingerChain& c, double phi, Eigen::Vector3d& point, Eigen::Vector3d& axis);

// The free closing path (Sec. III.A, Eq. 3): before contact the tendon torque T r_j balances the
// dorsal spring at every joint; a joint whose spring is weaker than T r_j at its limit rests on
// the stop.
std::array<double, kMaxPhalanges> free_path(const FingerModel& fm, double tension);

// Σ r_j θ_j: the tendon length a posture pulls in from the extended finger.
inline double tendon_excursion(const FingerModel& fm,
                               const std::array<double, kMaxPhalanges>& theta) {
  double e = 0;
  for (int k = 0; k < fm.chain.n; ++k)
    e += fm.finger->phalanges[static_cast<size_t>(k)].tendon_moment_arm_m * theta[k];
  return e;
}

// The three fingers of Ω = {1, 2, 3} of `hand`.
Fingers make_fingers(const Hand& hand);

}  // namespace foldhand::model::inhand
