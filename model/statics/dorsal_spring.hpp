#pragma once
// Dorsal extension spring across a flexion joint (Eq. 3, Fig. 4b), templated on the scalar.
// Anchors at l_{n−1}, l_n from the joint centre with angle A = α0 + γ between them. The straight
// spring touches the grooved bearing (radius r1) when it becomes tangent to it, i.e. when
//   A_c = acos(r1/l_{n−1}) + acos(r1/l_n),   γ_c = A_c − α0   (derived; the paper leaves γ_c
//   implicit),
// after which it is two tangents and an arc: √(l_{n−1}² − r1²) + √(l_n² − r1²) + B·r1, B = A − A_c.
// The two branches meet at γ_c with equal value and slope, which tests check.
#include <cmath>
#include <type_traits>

#include "model/hand/hand.hpp"

namespace foldhand::model::inline statics {

inline double dorsal_contact_angle(const DorsalSpring& s) {
  return std::acos(s.bearing_radius_m / s.anchor_proximal_m) +
         std::acos(s.bearing_radius_m / s.anchor_distal_m) - s.alpha0_rad;
}

// l_{n,s}(γ) of Eq. 3, with the contact angle γ_c = dorsal_contact_angle(s) given (the torque
// below needs it twice; computing it once saves two acos per call in the statics' hot loop).
template <typename T>
T dorsal_spring_length(const DorsalSpring& s, const T& gamma, double gamma_c) {
  using std::cos;
  using std::sqrt;
  const double l1 = s.anchor_proximal_m, l2 = s.anchor_distal_m, r = s.bearing_radius_m;
  if (gamma <= T(gamma_c))
    return sqrt(T(l1 * l1 + l2 * l2) - T(2 * l1 * l2) * cos(T(s.alpha0_rad) + gamma));
  return T(std::sqrt(l1 * l1 - r * r) + std::sqrt(l2 * l2 - r * r)) + (gamma - T(gamma_c)) * T(r);
}

// l_{n,s}(γ) of Eq. 3.
template <typename T>
T dorsal_spring_length(const DorsalSpring& s, const T& gamma) {
  return dorsal_spring_length(s, gamma, dorsal_contact_angle(s));
}

// Spring tension T_n = k_n (l − l0) at length l, zero while slack (an extension spring cannot
// push).
template <typename T>
T dorsal_spring_tension_at_length(const DorsalSpring& s, const T& length) {
  const T stretch = length - T(s.free_length_m);
  return stretch > T(0) ? T(s.rate_n_per_m) * stretch : T(0);
}

// The same at joint angle γ.
template <typename T>
T dorsal_spring_tension(const DorsalSpring& s, const T& gamma) {
  return dorsal_spring_tension_at_length(s, dorsal_spring_length(s, gamma));
}

namespace detail {
// One length, one γ_c: the same operations as dorsal_spring_tension(s, γ) · dl/dγ, so the same
// doubles, without computing the length and the contact angle three times over.
template <typename T>
T dorsal_spring_torque(const DorsalSpring& s, const T& gamma, double gamma_c) {
  using std::sin;
  if (s.rate_n_per_m <= 0) return T(0);
  const T len = dorsal_spring_length(s, gamma, gamma_c);
  const T dl = gamma <= T(gamma_c)
                   ? T(s.anchor_proximal_m * s.anchor_distal_m) * sin(T(s.alpha0_rad) + gamma) / len
                   : T(s.bearing_radius_m);
  return -dorsal_spring_tension_at_length(s, len) * dl;
}
}  // namespace detail

// Torque of the spring about the joint, positive in flexion: −dE/dγ = −T_n · dl/dγ.
inline double dorsal_spring_torque(const DorsalSpring& s, double gamma) {
  return detail::dorsal_spring_torque(s, gamma, dorsal_contact_angle(s));
}

// The same with γ_c = dorsal_contact_angle(s) given (a constant of the spring: callers that
// evaluate one spring many times compute it once).
inline double dorsal_spring_torque(const DorsalSpring& s, double gamma, double gamma_c) {
  return detail::dorsal_spring_torque(s, gamma, gamma_c);
}

// The same for a non-arithmetic scalar (ceres::Jet: the in-hand equilibrium differentiates it).
// One implementation for both; arithmetic arguments (int, float) go to the double overload.
template <typename T>
requires(!std::is_arithmetic_v<T>) T dorsal_spring_torque(const DorsalSpring& s, const T& gamma) {
  return detail::dorsal_spring_torque(s, gamma, dorsal_contact_angle(s));
}

}  // namespace foldhand::model::inline statics
