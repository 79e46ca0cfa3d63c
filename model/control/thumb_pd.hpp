#pragma once
// The thumb's force-control law (Fig. 7, Sec. III.C): one period of the discrete PD loop in its
// incremental form,
//   e_k  = F_set − F_k                       (clamped to ±error_limit)
//   Δu_k = clamp(k_p e_k + k_d (e_k − e_{k−1}) / T_s, ±output_clamp)
// with the derivative term left out on the first period (no derivative kick at start-up) and when
// T_s ≤ 0. Δu is the thumb servo's winding increment (positive: more tendon, more force); the
// law has integral action (Δu = 0 only at e = 0), which the in-hand simulator's stage G uses.
//
// This is the one reference of the law: the in-hand simulator runs it (model/inhand/), and the
// firmware tests compare the generated header's Q16 integer version (firmware_params/) with it.
// Units are the caller's: gains in output unit per force unit (deg/N is the same number as
// mdeg/mN). Templated on the scalar (double, ceres::Jet).
#include <limits>

#include "model/hand/hand.hpp"

namespace foldhand::model::control {

struct ThumbPd {
  double setpoint = 0;      // F_set
  double kp = 0;            // output per unit force error
  double kd = 0;            // output·s per unit force error
  double period_s = 0;      // T_s
  double output_clamp = 0;  // largest |Δu| per period
  // |e| cap; the firmware's keeps its Q16 products inside int64 (HAND_THUMB_ERROR_LIMIT_MN).
  double error_limit = std::numeric_limits<double>::infinity();
};

// The hand file's law (model::Control): force in N, output in deg of thumb servo winding.
inline ThumbPd thumb_pd_from_control(const Control& c) {
  ThumbPd pd;
  pd.setpoint = c.thumb_force_setpoint_n;
  pd.kp = c.kp_deg_per_n;
  pd.kd = c.kd_deg_s_per_n;
  pd.period_s = c.loop_period_s;
  pd.output_clamp = c.output_clamp_deg;
  return pd;
}

template <typename T>
struct ThumbPdState {
  T prev_error = T(0);  // e_{k−1}
  bool primed = false;  // false until the first period
};

// One period: the increment Δu_k for the force F_k, the state advanced to e_k.
template <typename T>
T thumb_pd_step(const ThumbPd& pd, const T& force, ThumbPdState<T>& state) {
  T e = T(pd.setpoint) - force;
  if (e > T(pd.error_limit)) e = T(pd.error_limit);
  if (e < T(-pd.error_limit)) e = T(-pd.error_limit);
  const T de = state.primed && pd.period_s > 0 ? T((e - state.prev_error) / T(pd.period_s)) : T(0);
  state.prev_error = e;
  state.primed = true;
  T u = T(pd.kp) * e + T(pd.kd) * de;
  if (u > T(pd.output_clamp)) u = T(pd.output_clamp);
  if (u < T(-pd.output_clamp)) u = T(-pd.output_clamp);
  return u;
}

}  // namespace foldhand::model::control
