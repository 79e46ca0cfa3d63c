#pragma once
// The hand as a tree of links and joints, the form URDF (ROS) and MJCF (MuJoCo) describe robots
// in, built once from a Hand so both writers (urdf_writer.hpp, mjcf_writer.hpp) say the same thing.
//
// The tree reproduces the kinematics of model/kinematics/finger_chain.hpp exactly:
//   palm ── <frame>_abduction (revolute about −side·z at the fan axis; fixed for the middle)
//        └─ <frame>_frame ── <finger>_base (the mount pose, then the compliant base axis)
//                         └─ <finger>_base_link ── <finger>_j1 (about x) ── <finger>_p1 ── …
//                                                                     └─ <finger>_tip (fixed)
// so that joint angles [φ, β, θ_1 … θ_n] put every link where finger_pose puts it (tested against
// urdfdom's parser and MuJoCo's forward kinematics, tests/export/).
//
// What the formats cannot hold is approximated and said so in each file's header comment: the
// dorsal springs (Eq. 3, nonlinear) become linear joint springs fitted over the joint's range,
// the palm's single servo and tendons (Eq. 9) become quartic joint equalities in MJCF
// (palm_coupling.hpp) and independent frames in URDF, and masses come from solid boxes of one
// density. A frame carries one plate, towards the (last) finger mounted on it; a frame without a
// finger gets a 50 mm plate along its +y.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "model/hand/hand.hpp"

namespace foldhand::model::exporting {

// A solid box in its link's frame: the link's visual, collision and (with the density) inertia.
struct LinkBox {
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  // full edge lengths
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0;  // about the link's z (the palm plates point at their finger)
};

struct Link {
  std::string name;
  LinkBox box;
  double mass_kg = 0;
  Eigen::Matrix3d inertia_kg_m2 = Eigen::Matrix3d::Zero();  // about the box centre, box axes
};

// A point of interest on a link: each fingertip (distal end on the axis, as finger_pose's `tip`)
// and each pad (the distal contact candidate, where the FlexiForce sensor sits).
struct Site {
  std::string name, link;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
};

struct Joint {
  enum class Type { kFixed, kRevolute };
  std::string name;
  Type type = Type::kFixed;
  std::string parent, child;
  // The joint frame in the parent link's frame: translation, then R = Rz(yaw)·Ry(pitch)·Rx(roll)
  // (URDF's rpy and the hand file's convention).
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // unit, in the joint frame
  double lower_rad = 0, upper_rad = 0;
  // A linear spring τ = −k (q − q_ref) (MJCF's stiffness and springref): the compliant bases'
  // torsion springs exactly, the dorsal springs as a least-squares line over the joint's range.
  double stiffness_nm_per_rad = 0;
  double spring_reference_rad = 0;
  double spring_fit_error_nm = 0;  // largest |τ_Eq.3 − τ_line| over the range (dorsal springs)
  // The largest torque the joint's drive can apply (URDF's effort limit): a flexion joint its
  // servo's tendon force × moment arm, a palm frame the palm servo's stall torque (an upper
  // bound); 0 for the passive compliant bases and where the servo's torque is not known.
  double effort_nm = 0;
};

// A finger's flexor tendon: length Σ r_j θ_j (the excursion its servo pulls in), driven by the
// finger's servo through its pulley.
struct Tendon {
  std::string name;
  std::vector<std::pair<std::string, double>> joints;  // joint, moment arm r_j [m]
  double length_min_m = 0, length_max_m = 0;           // over the joints' ranges
  std::string servo;
  double max_force_n = 0;  // servo stall torque / pulley radius (0: not known)
  // The servo pulses at the two ends of [length_min_m, length_max_m] (model/palm/servo_map.hpp:
  // tendon length 0, the extended finger, at the servo's released end; winding = length / pulley
  // radius); known only when the servo and a pulley radius > 0 are.
  bool pulses_known = false;
  double pulse_at_length_min_us = 0, pulse_at_length_max_us = 0;
};

struct HandDescription {
  std::string name;
  std::string root;  // "palm"
  std::vector<Link> links;
  std::vector<Joint> joints;  // parents before children
  std::vector<Site> sites;
  std::vector<Tendon> tendons;
  double density_kg_m3 = 0;
  double friction_mu = 0;
  // Why the palm does not fold (model/palm/palm_folds.hpp: e.g. a fixed palm without a palm
  // servo), "" when it does. A palm that does not fold gets no palm actuator.
  std::string palm_fold_refusal;
};

struct DescriptionOptions {
  // [E] Solid boxes of PLA (1240 kg/m³). The printed parts are lighter (infill) and the servos
  // and board heavier; masses are for visualisation and rough dynamics only.
  double density_kg_m3 = 1240;
};

// Throws std::invalid_argument when the density is not positive.
HandDescription describe_hand(const Hand& hand, const DescriptionOptions& options = {});

}  // namespace foldhand::model::exporting
