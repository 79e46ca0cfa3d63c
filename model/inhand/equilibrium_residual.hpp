#pragma once
// Item 3 of inhand_simulation.hpp: the equilibrium residual of one instant, one row per unknown
// (state_view.hpp), all in N, templated for Ceres' Jets:
//   Σ F_i + m g = 0,   Σ (c_i − o) × F_i / r = 0                          (object wrench, Eq. 11)
//   a_i · ((t_i − b_i) × (−F_i)) − k_β,i (β_i − β_0,i) + τ_stop(β_i) = 0   (compliant bases)
//   T r_j + τ_dorsal,j(θ_j) + a_j · ((t_i − j_j) × (−F_i)) + τ_stop,j = 0, Σ r_j θ_j = e_i
//                                    (an underactuated finger, J_cᵀ f = τ at the servo's e_i)
// or, for a pinned finger, θ and T held.
#include <array>

#include "model/inhand/contact_law.hpp"
#include "model/inhand/finger_model.hpp"
#include "model/inhand/state_view.hpp"
#include "model/statics/dorsal_spring.hpp"

namespace foldhand::model::inhand {

struct EquilibriumResidual {
  const Fingers* fingers;
  const Instant* s;
  const ContactParams* P;
  std::array<Eigen::Vector3d, kF> axis_point, axis_dir;
  // Relaxation through a snap (EquilibriumPath::relax): viscous terms −c (x − x_prev) on the
  // object and base rows, one backward-Euler step of overdamped motion; nullptr in equilibrium
  // solves.
  const StateVector* x_prev = nullptr;
  double damping_scale = 1;  // pseudo-time step grows as the motion settles

  template <typename T>
  bool operator()(const T* x_, T* res_) const {
    const StateView<const T> x(x_);
    const ResidualView<T> res(res_);
    const Vec3<T> o = x.center_vector();
    const T* w = x.rotation();
    Vec3<T> force = s->gravity_force.cast<T>();
    Vec3<T> moment = Vec3<T>::Zero();
    for (int i = 0; i < kF; ++i) {
      const FingerModel& fm = (*fingers)[i];
      auto q = joint_vector(fm.chain, s->phi[i], x.base(i), s->theta[i]);
      for (int k = 0; k < fm.chain.n; ++k) q[2 + k] = x.joint(i, k);
      const FingerPose<T> pose = finger_pose(fm.chain, q.data());
      const Vec3<T> t = pose.contact[fm.chain.n - 1];
      const ContactEval<T> c = eval_contact(*P, o, w, s->orientation, s->anchor_body[i], t);
      force += c.force;
      moment += (c.point - o).cross(c.force);
      // Torque of the object's reaction −F on the finger about its base axis, against the spring
      // and, beyond the range, the stop plate.
      const T beta = x.base(i);
      T tau = axis_dir[i].cast<T>().dot((t - axis_point[i].cast<T>()).cross(-c.force));
      tau -= T(fm.k_beta) * (beta - T(fm.beta0));
      tau += stop_torque(P->k_stop, fm.chain.base_min, fm.chain.base_max, beta);
      res.base_torque(i) = tau / T(fm.lever_m);
      if (s->pinned[i]) {
        for (int k = 0; k < kMaxPhalanges; ++k)
          res.joint_torque(i, k) = (x.joint(i, k) - T(s->pinned_theta[i][k])) * T(P->k_n * P->r);
        res.tendon(i) = x.tension(i) - T(s->pinned_tension[i]);
      } else {
        // Underactuated finger (MODEL-NOTES §2, J_cᵀ f = τ): at each joint the tendon torque T r_j
        // and the dorsal spring balance the pad's reaction; the servo fixes the tendon length.
        T excursion = T(0);
        for (int k = 0; k < kMaxPhalanges; ++k) {
          if (k >= fm.chain.n) {
            res.joint_torque(i, k) = x.joint(i, k);
            continue;
          }
          const Phalanx& ph = fm.finger->phalanges[static_cast<size_t>(k)];
          const T th = x.joint(i, k);
          const Vec3<T> axis = pose.rotation[k].col(0);
          T tj = x.tension(i) * T(ph.tendon_moment_arm_m) + dorsal_spring_torque(ph.dorsal, th);
          tj += axis.dot((t - pose.joint[k]).cross(-c.force));
          tj += stop_torque(P->k_joint_stop, fm.chain.joint_min[k], fm.chain.joint_max[k], th);
          res.joint_torque(i, k) = tj / T(fm.lever_m);
          excursion += T(ph.tendon_moment_arm_m) * th;
        }
        res.tendon(i) = (excursion - T(s->excursion[i])) * T(P->k_n);
      }
    }
    for (int j = 0; j < 3; ++j) {
      res.force(j) = force[j];
      res.moment(j) = moment[j] / T(P->r);
    }
    if (x_prev) {
      // Damping as stiff as the skin: k_n per metre of the centre, per radian at the surface
      // (w is the rotation since the last solve) and per radian at each finger's pad.
      const StateView<const double> prev(x_prev->data());
      for (int j = 0; j < 3; ++j) {
        res.force(j) -= T(damping_scale * P->k_n) * (x.center(j) - T(prev.center(j)));
        res.moment(j) -= T(damping_scale * P->k_n * P->r) * x.rotation()[j];
      }
      for (int i = 0; i < kF; ++i)
        res.base_torque(i) -=
            T(damping_scale * P->k_n * (*fingers)[i].lever_m) * (x.base(i) - T(prev.base(i)));
    }
    return true;
  }
};

}  // namespace foldhand::model::inhand
