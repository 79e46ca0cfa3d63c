#pragma once
// The unknowns of the in-hand equilibrium (item 3 of inhand_simulation.hpp) and the residual rows
// that balance them, one row per unknown, as named views over the flat vectors Ceres solves:
//   x = [p (3), w (3), β_1..3, θ of each finger (kMaxPhalanges each, unused joints 0), T_1..3]
// p the sphere's centre, w its rotation increment since the last solve (angle-axis), β the
// compliant base angles, θ the flexion joints, T the tendon tensions. Templated on the scalar so
// the residual reads Jets through the same names (StateView<const ceres::Jet<…>>).
#include <array>
#include <type_traits>

#include "model/inhand/inhand_simulation.hpp"
#include "model/kinematics/finger_chain.hpp"
#include "model/kinematics/rotation.hpp"

namespace foldhand::model::inhand {

inline constexpr int kF = kInHandFingers;
inline constexpr int kBase0 = 6;
inline constexpr int kTheta0 = kBase0 + kF;
inline constexpr int kTension0 = kTheta0 + kF * kMaxPhalanges;
inline constexpr int kEqVars = kTension0 + kF;

using StateVector = std::array<double, kEqVars>;

// Unknowns by name; T may be const-qualified (a read-only view).
template <typename T>
class StateView {
 public:
  explicit StateView(T* x) : x_(x) {}
  T& center(int j) const { return x_[j]; }                                                // p_j
  T* rotation() const { return x_ + 3; }                                                  // w
  T& base(int finger) const { return x_[kBase0 + finger]; }                               // β_i
  T& joint(int finger, int k) const { return x_[kTheta0 + finger * kMaxPhalanges + k]; }  // θ_ik
  T* joints(int finger) const { return x_ + kTheta0 + finger * kMaxPhalanges; }
  T& tension(int finger) const { return x_[kTension0 + finger]; }  // T_i
  Vec3<std::remove_const_t<T>> center_vector() const {
    return Vec3<std::remove_const_t<T>>(x_[0], x_[1], x_[2]);
  }

 private:
  T* x_;
};

// Residual rows by name, in the unknowns' order (all in N: torques divided by a lever).
template <typename T>
class ResidualView {
 public:
  explicit ResidualView(T* r) : r_(r) {}
  T& force(int j) const { return r_[j]; }       // Σ F + m g
  T& moment(int j) const { return r_[3 + j]; }  // Σ (c − o) × F / r
  T& base_torque(int finger) const { return r_[kBase0 + finger]; }
  T& joint_torque(int finger, int k) const { return r_[kTheta0 + finger * kMaxPhalanges + k]; }
  T& tendon(int finger) const { return r_[kTension0 + finger]; }  // tendon length or tension

 private:
  T* r_;
};

}  // namespace foldhand::model::inhand
