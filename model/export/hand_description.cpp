#include "model/export/hand_description.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "model/palm/palm_folds.hpp"
#include "model/palm/servo_map.hpp"
#include "model/statics/dorsal_spring.hpp"

namespace foldhand::model::exporting {
namespace {

// Solid box: m = ρ·V, I = m/12 · diag(b² + c², a² + c², a² + b²) about its centre.
void set_mass(Link& l, double density) {
  const Eigen::Vector3d s = l.box.size_m;
  l.mass_kg = density * s.x() * s.y() * s.z();
  l.inertia_kg_m2 = Eigen::Vector3d(s.y() * s.y() + s.z() * s.z(), s.x() * s.x() + s.z() * s.z(),
                                    s.x() * s.x() + s.y() * s.y())
                        .asDiagonal();
  l.inertia_kg_m2 *= l.mass_kg / 12.0;
}

// τ(γ) of Eq. 3 fitted by a least-squares line over [lo, hi], written −k (γ − γ_ref): the closest
// linear joint spring a URDF/MJCF joint can carry. A slack or absent spring gives k = 0.
void fit_dorsal(const DorsalSpring& s, double lo, double hi, Joint& j) {
  constexpr int kSamples = 65;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  std::vector<std::pair<double, double>> pts;
  for (int i = 0; i < kSamples; ++i) {
    const double g = lo + (hi - lo) * i / (kSamples - 1);
    const double t = dorsal_spring_torque(s, g);
    pts.push_back({g, t});
    sx += g;
    sy += t;
    sxx += g * g;
    sxy += g * t;
  }
  const double den = kSamples * sxx - sx * sx;
  const double slope = den > 0 ? (kSamples * sxy - sx * sy) / den : 0;
  const double intercept = (sy - slope * sx) / kSamples;
  // A spring that opposes flexion has a falling torque line (slope < 0).
  j.stiffness_nm_per_rad = std::max(0.0, -slope);
  j.spring_reference_rad = j.stiffness_nm_per_rad > 0 ? intercept / j.stiffness_nm_per_rad : 0;
  double err = 0;
  for (const auto& [g, t] : pts)
    err = std::max(err, std::abs(t + j.stiffness_nm_per_rad * (g - j.spring_reference_rad)));
  j.spring_fit_error_nm = err;
}

// The palm: a hub at the fan axis as high as the stacked plates.
void add_palm_hub(HandDescription& d, const Palm& palm, double plate_m) {
  int lo = 0, hi = 0;
  for (const auto& f : palm.frames) {
    lo = std::min(lo, f.layer);
    hi = std::max(hi, f.layer);
  }
  Link l;
  l.name = d.root;
  const double r = std::max(palm.hole_radius_l1_m, 0.005);
  l.box.size_m = Eigen::Vector3d(2 * r, 2 * r, (hi - lo) * palm.layer_offset_d_m + plate_m);
  l.box.center_m.z() = 0.5 * (hi + lo) * palm.layer_offset_d_m;
  set_mass(l, d.density_kg_m3);
  d.links.push_back(l);
}

// Metacarpal frames: φ turns a frame by Rz(−side·φ) (finger_chain.hpp), i.e. about −side·z.
void add_frame(HandDescription& d, const Hand& hand, const PalmFrame& f, double plate_m) {
  const Palm& palm = hand.palm;
  Joint j;
  j.name = f.name + "_abduction";
  j.parent = d.root;
  j.child = f.name + "_frame";
  if (f.side == 0) {
    j.type = Joint::Type::kFixed;
  } else {
    j.type = Joint::Type::kRevolute;
    j.axis = Eigen::Vector3d(0, 0, -double(f.side));
    j.lower_rad = f.abduction_min_rad;
    j.upper_rad = f.abduction_max_rad;
    const int ps = hand.servo_index(palm.servo);
    if (ps >= 0) j.effort_nm = hand.servos[static_cast<size_t>(ps)].stall_torque_nm;
  }
  d.joints.push_back(j);
  // The frame's plate, from the axis to its finger's base, at its layer's height.
  Link l;
  l.name = j.child;
  Eigen::Vector2d to(0, 0.05);
  for (const auto& fi : hand.fingers)
    if (fi.frame == f.name) to = fi.mount.position_m.head<2>();
  const double len = std::max(to.norm(), 1e-3);
  l.box.size_m = Eigen::Vector3d(0.012, len, plate_m);
  l.box.center_m = Eigen::Vector3d(0.5 * to.x(), 0.5 * to.y(), f.layer * palm.layer_offset_d_m);
  l.box.yaw_rad = std::atan2(-to.x(), to.y());  // the box's y along the plate
  set_mass(l, d.density_kg_m3);
  d.links.push_back(l);
}

// A finger: its compliant base, its phalanges on flexion joints, the pad and tip sites, and the
// tendon over its joints with the servo pulses at its two length ends.
void add_finger(HandDescription& d, const Hand& hand, const Finger& fi) {
  const std::string& n = fi.name;
  // The compliant base: joint frame at the mount, rotating about the base axis.
  Joint base;
  base.name = n + "_base";
  base.type = Joint::Type::kRevolute;
  base.parent = fi.frame + "_frame";
  base.child = n + "_base_link";
  base.origin_m = fi.mount.position_m;
  base.rpy_rad = fi.mount.rpy_rad;
  base.axis = fi.base.axis.normalized();
  base.lower_rad = fi.base.min_rad;
  base.upper_rad = fi.base.max_rad;
  base.stiffness_nm_per_rad = fi.base.spring.rate_nm_per_rad;
  base.spring_reference_rad = fi.base.spring.unloaded_angle_rad;
  d.joints.push_back(base);
  {
    Link l;  // the base's rotating part: a small block under the first joint
    l.name = base.child;
    const double w = fi.phalanges.empty() ? 0.01 : fi.phalanges.front().width_m;
    l.box.size_m = Eigen::Vector3d(w, 0.006, 0.006);
    l.box.center_m.y() = -0.003;
    set_mass(l, d.density_kg_m3);
    d.links.push_back(l);
  }
  Tendon t;
  t.name = n + "_tendon";
  t.servo = fi.servo;
  const int si = hand.servo_index(fi.servo);
  if (si >= 0 && fi.tendon_pulley_radius_m > 0)
    t.max_force_n =
        hand.servos[static_cast<size_t>(si)].stall_torque_nm / fi.tendon_pulley_radius_m;
  std::string parent = base.child;
  double along = 0;  // the previous phalanx's length: where this joint sits on it
  for (size_t k = 0; k < fi.phalanges.size(); ++k) {
    const Phalanx& p = fi.phalanges[k];
    Joint j;
    j.name = n + "_j" + std::to_string(k + 1);
    j.type = Joint::Type::kRevolute;
    j.parent = parent;
    j.child = n + "_p" + std::to_string(k + 1);
    j.origin_m = Eigen::Vector3d(0, along, 0);
    j.axis = Eigen::Vector3d::UnitX();
    j.lower_rad = p.joint_min_rad;
    j.upper_rad = p.joint_max_rad;
    fit_dorsal(p.dorsal, p.joint_min_rad, p.joint_max_rad, j);
    j.effort_nm = t.max_force_n * p.tendon_moment_arm_m;
    d.joints.push_back(j);
    // The phalanx: along +y from its joint, palmar face at +z (finger_pose's frame).
    Link l;
    l.name = j.child;
    l.box.size_m = Eigen::Vector3d(p.width_m, p.length_m, p.thickness_m);
    l.box.center_m.y() = 0.5 * p.length_m;
    set_mass(l, d.density_kg_m3);
    d.links.push_back(l);
    t.joints.push_back({j.name, p.tendon_moment_arm_m});
    t.length_min_m += p.tendon_moment_arm_m * p.joint_min_rad;
    t.length_max_m += p.tendon_moment_arm_m * p.joint_max_rad;
    parent = j.child;
    along = p.length_m;
    if (k + 1 == fi.phalanges.size()) {
      d.sites.push_back({n + "_pad", j.child,
                         Eigen::Vector3d(0, p.contact_at * p.length_m, 0.5 * p.thickness_m)});
      d.sites.push_back({n + "_tip", j.child, Eigen::Vector3d(0, p.length_m, 0)});
    }
  }
  if (si >= 0 && fi.tendon_pulley_radius_m > 0) {
    const Servo& s = hand.servos[static_cast<size_t>(si)];
    if (s.pulse_min_us < s.pulse_max_us && s.travel_rad > 0 &&
        (s.direction == 1 || s.direction == -1)) {
      const ServoMap map(s);
      t.pulses_known = true;
      t.pulse_at_length_min_us =
          map.pulse_at_winding_us(pulley_angle_rad(t.length_min_m, fi.tendon_pulley_radius_m));
      t.pulse_at_length_max_us =
          map.pulse_at_winding_us(pulley_angle_rad(t.length_max_m, fi.tendon_pulley_radius_m));
    }
  }
  d.tendons.push_back(t);
}

}  // namespace

HandDescription describe_hand(const Hand& hand, const DescriptionOptions& options) {
  if (!(options.density_kg_m3 > 0) || !std::isfinite(options.density_kg_m3))
    throw std::invalid_argument("density must be a number > 0 (kg/m^3)");
  HandDescription d;
  d.name = hand.name;
  d.root = "palm";
  d.density_kg_m3 = options.density_kg_m3;
  d.friction_mu = hand.contact.friction_mu;
  d.palm_fold_refusal = palm_fold_refusal(hand);
  const Palm& palm = hand.palm;
  // [E] A fixed palm may leave the fan's numbers out (hand-file.md, "Fixed palm"): its plates get
  // 3 mm so that every box has a positive size (MuJoCo refuses a zero one).
  const double plate_m = palm.plate_thickness_b_m > 0 ? palm.plate_thickness_b_m : 0.003;

  add_palm_hub(d, palm, plate_m);
  for (const auto& f : palm.frames) add_frame(d, hand, f, plate_m);

  for (const auto& fi : hand.fingers) add_finger(d, hand, fi);
  return d;
}

}  // namespace foldhand::model::exporting
