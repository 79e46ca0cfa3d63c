#pragma once
// The paper's Eq. 4 — the force on phalanx n "in the direction perpendicular to the phalanx" —
// as a cross-check of the virtual-work statics (finger_statics.hpp; MODEL-NOTES §2):
//
//   F_n = T (cos θ_{2n−1} − cos θ_{2n+1}) + T_n cos θ_{2n_i+n−1} − T_{n+1} cos θ_{2n_i+n},  n < n_i
//   F_n = T cos θ_{2n−1} + T_n cos θ_{2n_i+n−1},                                           n = n_i
//
// The paper does not say what the θ's are (Fig. 4a's routing is drawn, not described). Our
// interpretation, chosen because it makes the indices contiguous (1 … 3n_i − 1) and every term
// a force the tendon or a spring applies to phalanx n:
//  - Lines 1 … 2n_i − 1 are the tendon's straight segments: odd line 2k − 1 crosses joint k (from
//    the distal hole of phalanx k − 1, or the base hole, to the proximal hole of phalanx k); even
//    line 2k runs inside phalanx k between its two holes, so it pulls both holes of the same rigid
//    body equally and oppositely and drops out of Eq. 4 — which is why Eq. 4 never uses θ_{2n}.
//    The tendon ends at the proximal hole of the last phalanx.
//  - Lines 2n_i … 3n_i − 1 are the dorsal springs: line 2n_i + k − 1 is spring k across joint k.
//  - θ_m (in row n) is the angle between the outward palmar normal of phalanx n and line m's
//    direction pointing proximally, i.e. from the line's distal attachment towards its proximal
//    one. A line pulls its distal attachment proximally (+cos θ) and its proximal attachment
//    distally (−cos θ): exactly Eq. 4's signs. Because phalanges n and n + 1 have different
//    normals, the one θ_{2n+1} that the paper writes in rows n and n + 1 is two numbers here,
//    differing by the flexion γ_{n+1}. A spring wrapped on its grooved bearing (γ > γ_c, Eq. 3)
//    leaves its two anchors along two different tangents; each row uses the line at its own anchor.
//
// Routing geometry (all [E]stimates, in the finger's flexion plane, phalanx k's frame: y along the
// phalanx from joint k, z palmar):
//  - Tendon holes at the palmar offset r_k = tendon_moment_arm_m of the joint they flank and set
//    back s_k = ratio · r_k from it: the proximal hole of phalanx k at (s_k, r_k), the distal hole
//    of phalanx k − 1 at (L_{k−1} − s_k, r_k) (the base hole at (−s_1, r_1) in the base frame). The
//    crossing segment's distance from joint k — the tendon's true moment arm — is then
//      r_eff,k(γ) = r_k cos(γ/2) + s_k sin(γ/2),
//    r_k at γ = 0 only; the virtual-work model uses the constant r_k. The holes of one joint meet
//    at γ = π − 2 atan(r_k/s_k) (past it the segment would reverse and extend the joint), so the
//    setback must exceed r_k / tan((π − γ_max)/2) = 1.6 r_k for the 116° joints: the default ratio
//    2 keeps them apart up to 126.9°, and r_eff grows from r_k to 2.23 r_k at 116°.
//    (No fixed hole placement gives a constant arm; a tendon wrapping a pulley at the joint would.)
//  - Dorsal spring k: anchors at l_{k−1} on phalanx k − 1 and l_k on phalanx k from joint k, each
//    α0/2 off the dorsal normal (−z), so the angle between them is A = α0 + γ (Eq. 3's only
//    geometric input; the symmetric split is our choice). While γ ≤ γ_c the spring is the chord;
//    beyond, each end runs along its tangent to the bearing of radius r1 centred on the joint, and
//    the bearing takes the resultant through the joint axis (`bearing_force`).
//
// What Eq. 4 is, physically: the palmar component of the net tendon and spring force on phalanx n.
// The contact force f_n equals it only if the joints transmit no palmar force, because phalanx n's
// full balance is
//   f_n = F_n + (R_n − R_{n+1} + B_{n+1}) · z_n,
// R_k the reaction of joint k on phalanx k, B_{k+1} the bearing of spring k + 1. The moments, which
// decide f in the virtual-work statics, are not in Eq. 4 at all. Consequences (tests in
// tests/grasp/statics_test.cpp, figures in model/statics/README.md):
//  - A straight finger has a straight tendon: Eq. 4 gives zero tendon force on every phalanx while
//    virtual work gives f_{n_i} = T r_{n_i} / a_{n_i}.
//  - The two agree exactly for the distal phalanx (or a one-phalanx finger) when its contact lies
//    at the centre of pressure a* = M_n / F_n of the forces Eq. 4 sums (M_n their moment about
//    joint n), given moment arms r_eff in the virtual-work torques.
//  - The moments of Eq. 4's forces (with the bearing reactions) about each joint k, summed over
//    phalanges k … n_i, are τ_k = T r_eff,k + τ_dorsal,k: the torque balance virtual work solves.
#include <Eigen/Core>
#include <array>

#include "model/hand/hand.hpp"
#include "model/kinematics/finger_chain.hpp"

namespace foldhand::model::inline statics {

// θ's of one row of Eq. 4 (rad), evaluated in phalanx n's frame (see above). `*_out` are unused
// in the last row.
struct Eq4Row {
  double tendon_in = M_PI / 2;   // θ_{2n−1}: tendon segment across joint n
  double tendon_out = M_PI / 2;  // θ_{2n+1}: tendon segment across joint n + 1
  double spring_in = M_PI / 2;   // θ_{2n_i+n−1}: dorsal spring n at its distal anchor
  double spring_out = M_PI / 2;  // θ_{2n_i+n}: dorsal spring n + 1 at its proximal anchor
};

// Eq. 4 literally: row n (1-based) of a finger with n_i phalanges, tendon tension T, spring
// tensions T_n and T_{n+1} (the latter unused when n = n_i).
double paper_eq4_row(int n, int n_i, double tendon_tension_n, double spring_n, double spring_next,
                     const Eq4Row& theta);

struct Eq4Routing {
  double hole_setback_ratio = 2.0;  // s_k / r_k [E]
};

// Eq. 4 evaluated on the routing above at flexion angles γ_1 … γ_n (q[2 …] of the chain), with
// the vectors needed to relate it to the virtual-work statics. Planar coordinates (y, z) are in
// the finger base frame's flexion plane, origin at joint 1.
struct PaperEq4 {
  int n = 0;
  std::array<Eq4Row, kMaxPhalanges> theta{};
  std::array<double, kMaxPhalanges> spring_tension{};  // T_k of Eq. 3 (N)
  std::array<double, kMaxPhalanges> force{};           // F_{i,n} of Eq. 4 (N), palmar positive
  std::array<double, kMaxPhalanges> moment_arm{};      // r_eff,k (m)
  bool holes_clear = true;  // every r_eff,k > 0 (past the holes' meeting angle it is not)
  // Moment about joint k of the forces row k sums, on phalanx k only (N·m, flexion positive).
  std::array<double, kMaxPhalanges> own_moment{};
  std::array<Eigen::Vector2d, kMaxPhalanges> net_force{};      // those forces as one vector
  std::array<Eigen::Vector2d, kMaxPhalanges> bearing_force{};  // B_k at joint k (on phalanx k−1)
  std::array<Eigen::Vector2d, kMaxPhalanges + 1> joint{};      // J_1 … J_n, then the tip
  std::array<double, kMaxPhalanges> orientation{};             // Θ_k = γ_1 + … + γ_k
  // Moment about joint k of every tendon/spring force on phalanges k … n (bearings included).
  std::array<double, kMaxPhalanges> subchain_moment{};
};

PaperEq4 paper_eq4(const Finger& finger, const double* flexion, double tendon_tension_n,
                   const Eq4Routing& routing = {});

}  // namespace foldhand::model::inline statics
