#pragma once
// Contact law of the in-hand model (item 2 of inhand_simulation.hpp; model/inhand/README.md,
// "Contacts"): a fingertip pad on the silicone skin against the sphere, as penalty springs with
// Coulomb friction inside the solve; and the stop plates of joints and compliant bases.
// Templated on the scalar (double, ceres::Jet).
#include <ceres/rotation.h>

#include <Eigen/Core>
#include <cmath>

#include "model/kinematics/finger_chain.hpp"
#include "model/kinematics/rotation.hpp"

namespace foldhand::model::inhand {

// Width of the rounded corner of the normal contact law (eval_contact).
inline constexpr double kContactWidth = 5e-6;

struct ContactParams {
  double r = 0, k_n = 0, k_t = 0, k_stop = 0, k_joint_stop = 0, mu = 0;
  // Skin compression not yet applied (stage G ramps the preload δ_pre in, see
  // Simulator::try_grasp).
  double delta_offset = 0;
};

// Stop plate at a joint limit: a stiff restoring torque beyond the range, zero inside.
template <typename T>
T stop_torque(double k, double lo, double hi, const T& a) {
  if (a > T(hi)) return -T(k) * (a - T(hi));
  if (a < T(lo)) return -T(k) * (a - T(lo));
  return T(0);
}

// Per-contact quantities of item 2, for scalar T.
template <typename T>
struct ContactEval {
  Vec3<T> pad, point, force, outward;
  T delta, f_n;
  Vec3<T> f_t;
  bool saturated = false;  // on the friction cone: sliding
};

// The contact of the pad at t with the sphere centred at o, turned by w since its orientation
// `orientation`, whose material point stuck to the pad is `anchor_body` (object frame).
template <typename T>
ContactEval<T> eval_contact(const ContactParams& P, const Vec3<T>& o, const T* w,
                            const Eigen::Matrix3d& orientation, const Eigen::Vector3d& anchor_body,
                            const Vec3<T>& t) {
  ContactEval<T> e;
  e.pad = t;
  const Vec3<T> d = t - o;
  const T dist = d.norm();
  e.f_n = T(0);
  e.f_t = Vec3<T>::Zero();
  e.force = Vec3<T>::Zero();
  // Guard: a pad at the sphere's centre has no outward direction (and ‖d‖'s derivative is NaN).
  if (!(dist > T(1e-12 * P.r))) {
    e.outward = Vec3<T>::UnitZ();
    e.point = o + e.outward * T(P.r);
    e.delta = T(P.r) - dist - T(P.delta_offset);
    return e;
  }
  e.outward = d / dist;
  e.point = o + e.outward * T(P.r);  // Eq. 10: ‖c − o‖ = r exactly
  e.delta = T(P.r) - dist - T(P.delta_offset);
  // Normal force: the penalty k_n·δ, its corner at δ = 0 rounded over a width w = kContactWidth
  // (softplus), so the Levenberg–Marquardt solves meet no kink where a pad lifts off; the force at
  // δ = 0 is k_n·w·ln 2 (≈ 7 mN), negligible against the 2 N setpoint.
  {
    using std::exp;
    using std::log;
    const T z = e.delta / T(kContactWidth);
    e.f_n = T(P.k_n * kContactWidth) * (z > T(30) ? z : log(T(1) + exp(z)));
  }
  if (e.f_n > T(1e-12)) {
    const Eigen::Vector3d a_ref = orientation * anchor_body;
    const T a_ref_t[3] = {T(a_ref.x()), T(a_ref.y()), T(a_ref.z())};
    T a_rot[3];
    ceres::AngleAxisRotatePoint(w, a_ref_t, a_rot);
    const Vec3<T> a = o + Vec3<T>(a_rot[0], a_rot[1], a_rot[2]);
    const Vec3<T> s = t - a;
    const Vec3<T> s_t = s - e.outward * s.dot(e.outward);
    const Vec3<T> f_stick = s_t * T(P.k_t);
    // Coulomb (item 2) inside the solve: the sticking spring force k_t·s_t is capped at the cone
    // μ·f_n by a smooth minimum, f_t = f_stick / (1 + (|f_stick|/μf_n)^8)^(1/8) (within 9 % of
    // the sharp cap at its corner, exact far from it). A contact whose spring is stretched past
    // the cone slides: the anchor is moved after the solve (EquilibriumPath::
    // update_sliding_anchors), so the path is remembered. (A return mapping between sticking
    // solves converged only linearly: 60 passes left a tripod 4 % outside its cone.)
    using std::pow;
    const T ratio2 = f_stick.squaredNorm() / (T(P.mu * P.mu) * e.f_n * e.f_n);
    if (ratio2 > T(1e4)) {  // far past the cone the smooth cap is the sharp one (no overflow)
      using std::sqrt;
      e.f_t = f_stick * (T(P.mu) * e.f_n / sqrt(f_stick.squaredNorm()));
    } else {
      const T r8 = ratio2 * ratio2 * ratio2 * ratio2;
      e.f_t = f_stick / pow(T(1) + r8, T(0.125));
    }
    e.saturated = ratio2 > T(1);
    e.force = -e.outward * e.f_n + e.f_t;  // the pad pushes the object away from itself
  }
  return e;
}

}  // namespace foldhand::model::inhand
