#pragma once
// The parametric hand: plain value types, SI units throughout (m, rad, N, N·m). The YAML file
// (model/hand/hand_yaml.hpp) carries units in its key names and converts once, at the edge.
//
// Conventions (README, "Model"):
//  - Palm base frame b_h: origin on the fan's base axis, z along that axis (the palm normal,
//    pointing palmar, i.e. the side the fingers flex towards), y distal along the middle finger,
//    x radial (towards the thumb side). Right-handed.
//  - A metacarpal frame rotates about z by −side·φ, φ ≥ 0 its abduction from the adducted pose
//    (side +1 thumb side, −1 little side, 0 the fixed middle frame), so abduction always moves a
//    frame away from the middle finger: thumb side towards +x, little side towards −x.
//  - A finger's base frame b_f (pose `mount` in its metacarpal frame): the finger extends along
//    +y, flexion joints turn about +x (flexing towards +z), the compliant base turns about `axis`.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace foldhand::model::inline hand {

// Spring wire materials with the moduli used to turn wire geometry into rates.
enum class WireMaterial { kMusicWire, kStainless302 };

// A helical torsion spring described by its wire geometry (the paper's d × OD × coils × free
// angle notation).
struct TorsionSpringGeometry {
  double wire_diameter_m = 0;
  double outer_diameter_m = 0;
  double total_coils = 0;
  double free_leg_angle_rad =
      0;  // angle between the legs when unloaded (datasheet "free position")
  WireMaterial material = WireMaterial::kMusicWire;
};

// A torsion spring as the model uses it: a rate and the joint angle at which it is unloaded.
// `rate_nm_per_rad` is always resolved (from `geometry` when the file gave geometry).
struct TorsionSpring {
  double rate_nm_per_rad = 0;
  double unloaded_angle_rad = 0;  // joint angle (model convention) at which torque is zero
  std::optional<TorsionSpringGeometry> geometry;
};

// Dorsal extension spring across one flexion joint (Eq. 3, Fig. 4b): anchors at distances
// l_{n-1} (on the proximal side) and l_n (on the distal side) from the joint centre, angle α0
// between them at zero flexion; wraps on the grooved bearing of radius r1 once flexion passes γ_c.
struct DorsalSpring {
  double anchor_proximal_m = 0;  // l_{n-1}
  double anchor_distal_m = 0;    // l_n
  double bearing_radius_m = 0;   // r1
  double alpha0_rad = 0;         // α0
  double rate_n_per_m = 0;       // k_n
  double free_length_m = 0;      // l_{n,s0}
};

// One phalanx and the flexion joint at its proximal end.
struct Phalanx {
  double length_m = 0;
  double thickness_m = 0;  // palmar–dorsal; contact candidates sit on the palmar face
  double width_m = 0;
  double joint_min_rad = 0;
  double joint_max_rad = 0;
  double contact_at = 0.5;         // contact candidate, as a fraction of the length from the joint
  double tendon_moment_arm_m = 0;  // flexor tendon's moment arm about this joint
  DorsalSpring dorsal;             // extension spring across this joint
};

// The compliant rotating finger base (Fig. 2c): a passive revolute joint with a torsion spring.
struct CompliantBase {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit vector in the finger base frame
  double min_rad = 0;
  double max_rad = 0;
  TorsionSpring spring;
};

// Pose of a finger's base frame in its metacarpal frame: translation, then roll-pitch-yaw
// (R = Rz(yaw)·Ry(pitch)·Rx(roll)).
struct Pose {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy_rad = Eigen::Vector3d::Zero();
};

struct Finger {
  std::string name;
  std::string frame;  // metacarpal frame it is mounted on
  Pose mount;
  CompliantBase base;
  std::vector<Phalanx> phalanges;     // proximal first; one flexion joint per phalanx
  double tendon_pulley_radius_m = 0;  // finger servo pulley
  std::string servo;
  std::string sensor;  // fingertip sensor name ("" for none)
};

// One metacarpal frame of the fan-shaped palm (Fig. 2d, 4c).
struct PalmFrame {
  std::string name;
  int side = 0;                  // +1 thumb side, −1 little side, 0 fixed (middle)
  int layer = 0;                 // stacking layer; the frame's plate sits at z = layer · d
  double abduction_min_rad = 0;  // compression stop (adducted pose is 0)
  double abduction_max_rad = 0;  // abduction stop
  // Angular position of the tendon hole at φ = 0, from +y, positive towards the frame's own side
  // (towards +x for the side-0 frame). The hole sits at radius l1, height layer·d.
  double hole_angle_rad = 0;
};

// Torsion spring between two adjacent frames; it opens (abducts) the outer frame relative to the
// inner one. Its angle is φ_outer − φ_inner.
struct PalmSpring {
  std::string inner;
  std::string outer;
  TorsionSpring spring;
};

// A palm tendon: from the fixed middle frame outwards through the frames' holes (Eq. 9 for the
// thumb side is route {middle, index, thumb}); both tendons end on the palm servo's pulley.
struct PalmTendon {
  std::string name;
  std::vector<std::string> route;
};

struct Palm {
  double hole_radius_l1_m = 0;     // l1: hole distance from the base axis
  double layer_offset_d_m = 0;     // d: offset between adjacent frames' plates along the axis
  double plate_thickness_b_m = 0;  // b: each traversed plate adds b to the tendon path
  double pulley_radius_m = 0;      // palm servo pulley
  std::string servo;
  std::vector<PalmFrame> frames;
  std::vector<PalmSpring> springs;
  std::vector<PalmTendon> tendons;
};

// A hobby servo as the firmware drives it: a PWM pulse width maps linearly to an angle.
struct Servo {
  std::string name;
  std::string model;
  int channel = 0;
  double pulse_min_us = 0;
  double pulse_neutral_us = 0;
  double pulse_max_us = 0;
  double period_us = 0;   // PWM period (20000 µs at 50 Hz)
  double travel_rad = 0;  // angle swept from pulse_min to pulse_max
  int direction = 1;      // +1: longer pulse winds the tendon; −1: the reverse
  double stall_torque_nm = 0;
};

// FlexiForce front end: inverting op-amp, V_out = −V_ref·R_F/R_S, read by an ADC.
struct SensorFrontEnd {
  double v_ref_v = 0;
  double feedback_resistance_ohm = 0;  // R_F
  int adc_bits = 12;
  double adc_reference_v = 0;
};

struct Sensor {
  std::string name;
  std::string finger;
  std::string model;  // e.g. "FlexiForce A101"
  double full_scale_n = 0;
  SensorFrontEnd front_end;
};

// Contact model shared by all phalanges (silicone skin).
struct Contact {
  double friction_mu = 0;
};

// Thumb force control and safety limits (Sec. III.C, IV.B) as the firmware runs them.
struct Control {
  double thumb_force_setpoint_n = 0;  // 200 g in the paper
  double kp_deg_per_n = 0;            // PD: thumb servo angle increment per N of force error
  double kd_deg_s_per_n = 0;
  double loop_period_s = 0;
  double output_clamp_deg = 0;  // largest thumb command change per loop
  double max_fingertip_force_n = 0;
  double max_tendon_tension_n = 0;
};

// Outer dimensions the design must fit (length along y, width along x, thickness along z).
struct Envelope {
  double length_m = 0;
  double width_m = 0;
  double thickness_m = 0;
};

struct Hand {
  std::string name;
  Palm palm;
  std::vector<Finger> fingers;  // finger 1 (thumb) first: configuration Ω numbers index this list
  std::vector<Servo> servos;
  std::vector<Sensor> sensors;
  Contact contact;
  Control control;
  Envelope envelope;

  // Look-ups by name; return -1 when absent.
  int frame_index(const std::string& name) const;
  int finger_index(const std::string& name) const;
  int servo_index(const std::string& name) const;
  int sensor_index(const std::string& name) const;
};

}  // namespace foldhand::model::inline hand
