#pragma once
// Maps unit-cube points to joint vectors q = [φ, β, θ_1 … θ_n] of one finger for a hand state:
// each drawn joint uniformly over its range (the paper's Monte Carlo, Sec. III.A); the palm's one
// degree of freedom is the palm-servo angle, uniform over its travel, turned into this finger's
// frame angle by the fold table.
#include "model/kinematics/finger_chain.hpp"
#include "model/palm/palm_interpolator.hpp"
#include "model/workspace/hand_state.hpp"

namespace foldhand::model::inline workspace {

struct PostureSampler {
  const FingerChain* chain = nullptr;
  HandState state = HandState::kFixed;
  const PalmInterpolator* palm = nullptr;  // required for kFolding
  double closed_frame_angle = 0;           // φ of the finger's frame at the adducted palm

  // Unit-cube dimensions consumed per posture.
  int dims() const {
    return chain->n + (state == HandState::kFixed ? 0 : 1) + (state == HandState::kFolding ? 1 : 0);
  }

  // u has dims() entries in [0,1); q gets chain->dofs() entries.
  void posture(const double* u, double* q) const {
    const FingerChain& c = *chain;
    for (int k = 0; k < c.n; ++k)
      q[2 + k] = c.joint_min[k] + u[k] * (c.joint_max[k] - c.joint_min[k]);
    q[1] = state == HandState::kFixed ? 0.0 : c.base_min + u[c.n] * (c.base_max - c.base_min);
    q[0] = state == HandState::kFolding
               ? palm->frame_angle(c.frame, u[c.n + 1] * palm->max_servo_angle())
               : closed_frame_angle;
  }
};

}  // namespace foldhand::model::inline workspace
