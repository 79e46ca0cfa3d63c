#pragma once
// MJCF (MuJoCo's model format) of a hand: one body per link with a box geom (inertia from the
// density), hinge joints with their ranges and springs (compliant bases exactly; dorsal springs
// as lines fitted over each joint's range, the fit error in a comment), a site at every pad and
// fingertip, each finger's flexor as a fixed tendon (length Σ r_j θ_j) driven by a position
// actuator `<finger>_flexor` (the finger servo; force limited to its stall torque over its pulley
// radius when known). The palm: one servo whose tendons couple the frames nonlinearly (Eq. 9),
// carried as quartic joint equalities fitted to the fold table (palm_coupling.hpp). Hand geoms
// collide with objects but not with each other (contype 2, conaffinity 1).
#include <string>

#include "model/export/hand_description.hpp"
#include "model/export/palm_coupling.hpp"

namespace foldhand::model::exporting {

struct MjcfOptions {
  double tendon_servo_kp_n_per_m = 1e4;  // [E] a finger servo holding its tendon length
  double palm_servo_kp_nm_per_rad = 10;  // [E] the palm servo (or each frame) at its command
  // [E] The palm servo's reflected gear inertia and damping: the frames' joint equalities must
  // move the frames, not the servo (a bare pulley is lighter than they are), and the servo
  // settles without ringing (damping ratio ≈ 0.95 with the kp above).
  double palm_servo_armature_kg_m2 = 0.01;
  double palm_servo_damping_nms_per_rad = 0.6;
  // [E] Viscous damping on every joint (bearing and skin losses, unpublished). Without it the
  // light phalanges on their soft springs ring for seconds after a servo move.
  double joint_damping_nms_per_rad = 1e-4;
};

// With `palm` (fit_palm_coupling) the palm folds as in the hand: one hinge `palm_servo` (the
// servo's pulley) driven by one position actuator named after the palm servo, every frame tied to
// it by a joint equality. Without it (nullptr) each frame has its own position actuator.
std::string write_mjcf(const HandDescription& d, const std::string& provenance,
                       const PalmCoupling* palm = nullptr, const MjcfOptions& options = {});

}  // namespace foldhand::model::exporting
