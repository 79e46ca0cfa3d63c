#pragma once
// MJCF (MuJoCo's model format) of a hand: one body per link with a box geom (inertia from the
// density), hinge joints with their ranges and springs (compliant bases exactly; dorsal springs
// as lines fitted over each joint's range, the fit error in a comment), a site at every pad and
// fingertip, each finger's flexor as a fixed tendon (length Σ r_j θ_j) driven by a position
// actuator (the finger servo; force limited to its stall torque over its pulley radius when
// known). The palm's frames get one position actuator each: the real palm is one servo whose
// tendons couple them nonlinearly (Eq. 9); `foldhand palm table` gives their angles per servo
// angle. Hand geoms collide with objects but not with each other (contype 2, conaffinity 1).
#include <string>

#include "model/export/hand_description.hpp"

namespace foldhand::model::exporting {

struct MjcfOptions {
  double tendon_servo_kp_n_per_m = 1e4;  // [E] a finger servo holding its tendon length
  double palm_servo_kp_nm_per_rad = 1;   // [E] each palm frame held at its commanded angle
  // [E] Viscous damping on every joint (bearing and skin losses, unpublished). Without it the
  // light phalanges on their soft springs ring for seconds after a servo move.
  double joint_damping_nms_per_rad = 1e-4;
};

std::string write_mjcf(const HandDescription& d, const std::string& provenance,
                       const MjcfOptions& options = {});

}  // namespace foldhand::model::exporting
