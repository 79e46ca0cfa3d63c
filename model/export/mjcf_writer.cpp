#include "model/export/mjcf_writer.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "model/export/xml_text.hpp"

namespace foldhand::model::exporting {
namespace {

// MJCF quaternions are "w x y z"; R = Rz(yaw)·Ry(pitch)·Rx(roll).
std::string quat(const Eigen::Vector3d& rpy) {
  const Eigen::Quaterniond q = Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX());
  return xml_number(q.w()) + " " + xml_number(q.x()) + " " + xml_number(q.y()) + " " +
         xml_number(q.z());
}

struct Writer {
  const HandDescription& d;
  const MjcfOptions& options;
  const PalmCoupling* palm;
  std::map<std::string, const Link*> links;
  std::multimap<std::string, const Joint*> children;  // parent link → joints to its children
  std::multimap<std::string, const Site*> sites;
  std::ostringstream o;

  void body(const std::string& name, const Joint* in, int depth) {
    const std::string pad(static_cast<size_t>(2 * depth), ' ');
    o << pad << "<body name=\"" << xml_attribute(name) << "\"";
    if (in) o << " pos=\"" << xml_vector(in->origin_m) << "\" quat=\"" << quat(in->rpy_rad) << "\"";
    o << ">\n";
    if (in && in->type == Joint::Type::kRevolute) {
      o << pad << "  <joint name=\"" << xml_attribute(in->name) << "\" type=\"hinge\" axis=\""
        << xml_vector(in->axis) << "\" limited=\"true\" range=\"" << xml_number(in->lower_rad)
        << " " << xml_number(in->upper_rad) << "\" damping=\""
        << xml_number(options.joint_damping_nms_per_rad) << "\"";
      if (in->stiffness_nm_per_rad > 0)
        o << " stiffness=\"" << xml_number(in->stiffness_nm_per_rad) << "\" springref=\""
          << xml_number(in->spring_reference_rad) << "\"";
      o << "/>";
      if (in->spring_fit_error_nm > 0) {
        char buf[128];
        std::snprintf(buf, sizeof buf,
                      " <!-- dorsal spring (Eq. 3) as a line: within %.3g N·mm -->",
                      in->spring_fit_error_nm * 1e3);
        o << buf;
      }
      o << "\n";
    }
    const auto l = links.find(name);
    if (l != links.end()) {
      const LinkBox& b = l->second->box;
      o << pad << "  <geom name=\"" << xml_attribute(name) << "_box\" type=\"box\" size=\""
        << xml_vector(0.5 * b.size_m) << "\" pos=\"" << xml_vector(b.center_m) << "\" quat=\""
        << quat(Eigen::Vector3d(0, 0, b.yaw_rad)) << "\"/>\n";
    }
    for (auto [it, end] = sites.equal_range(name); it != end; ++it)
      o << pad << "  <site name=\"" << xml_attribute(it->second->name) << "\" pos=\""
        << xml_vector(it->second->position_m) << "\" size=\"0.002\"/>\n";
    for (auto [it, end] = children.equal_range(name); it != end; ++it)
      body(it->second->child, it->second, depth + 1);
    if (palm && name == d.root) {
      // The palm servo's pulley as a hinge of its own (a small sphere that touches nothing): the
      // frames follow it through the equalities below.
      o << pad << "  <body name=\"palm_servo_pulley\">\n"
        << pad << "    <joint name=\"palm_servo\" type=\"hinge\" axis=\"0 0 1\" limited=\"true\" "
        << "range=\"0 " << xml_number(palm->servo_max_rad) << "\" damping=\""
        << xml_number(options.palm_servo_damping_nms_per_rad) << "\" armature=\""
        << xml_number(options.palm_servo_armature_kg_m2) << "\"/>\n"
        << pad << "    <geom type=\"sphere\" size=\"0.004\" contype=\"0\" conaffinity=\"0\"/>\n"
        << pad << "  </body>\n";
    }
    o << pad << "</body>\n";
  }
};

}  // namespace

std::string write_mjcf(const HandDescription& d, const std::string& provenance,
                       const PalmCoupling* palm, const MjcfOptions& options) {
  Writer w{d, options, palm, {}, {}, {}, {}};
  for (const Link& l : d.links) w.links[l.name] = &l;
  for (const Joint& j : d.joints) w.children.insert({j.parent, &j});
  for (const Site& s : d.sites) w.sites.insert({s.link, &s});
  std::ostringstream& o = w.o;
  o << "<!-- " << xml_comment(d.name) << ", written by foldhand (" << xml_comment(provenance)
    << ").\n"
    << "     SI units, radians. Joint angles as in foldhand: <frame>_abduction = φ, <finger>_base\n"
    << "     = β, <finger>_jk = θ_k. Tendon <finger>_tendon: length Σ r_j θ_j, the excursion the\n"
    << "     finger servo pulls in. "
    << (palm ? "The palm: hinge palm_servo (the servo's pulley) and its actuator palm_fold;\n"
               "     the frames follow it through quartic joint equalities fitted to the fold "
               "table."
        : !d.palm_fold_refusal.empty()
            ? "The palm has no actuator: " + xml_comment(d.palm_fold_refusal) + "."
            : std::string("The palm is one servo in the hand; here each frame has its own "
                          "position\n     actuator: the hand's fold table could not be solved."))
    << "\n     Actuator pulses (foldhand palm, hand_params.h): a flexor's ctrl is the tendon\n"
       "     wound from the extended finger (pulley radius x winding angle)"
    << (palm ? "; palm_fold's is the\n     release angle from the wound, adducted end." : ".")
    << "\n    "
    << " Masses: solid boxes of " << xml_number(d.density_kg_m3) << " kg/m^3 [estimate];\n"
    << "     actuator gains [estimate]: tendon kp " << xml_number(options.tendon_servo_kp_n_per_m)
    << " N/m, palm kp " << xml_number(options.palm_servo_kp_nm_per_rad)
    << " N·m/rad, joint damping " << xml_number(options.joint_damping_nms_per_rad)
    << " N·m·s/rad. -->\n";
  o << "<mujoco model=\"" << xml_attribute(d.name) << "\">\n";
  o << "  <compiler angle=\"radian\" inertiafromgeom=\"true\"/>\n";
  o << "  <default>\n    <geom density=\"" << xml_number(d.density_kg_m3) << "\" friction=\""
    << xml_number(d.friction_mu)
    << " 0.005 0.0001\" contype=\"2\" conaffinity=\"1\" rgba=\"0.8 0.8 0.75 1\"/>\n"
    << "  </default>\n";
  o << "  <worldbody>\n";
  w.body(d.root, nullptr, 2);
  o << "  </worldbody>\n";
  o << "  <tendon>\n";
  for (const Tendon& t : d.tendons) {
    o << "    <fixed name=\"" << xml_attribute(t.name) << "\">\n";
    for (const auto& [joint, arm] : t.joints)
      o << "      <joint joint=\"" << xml_attribute(joint) << "\" coef=\"" << xml_number(arm)
        << "\"/>\n";
    o << "    </fixed>\n";
  }
  o << "  </tendon>\n";
  if (palm) {
    // Each frame's angle a quartic in the servo angle (fitted to the fold table): MuJoCo's
    // joint equality φ = Σ a_k s^k, with both reference positions 0.
    o << "  <equality>\n";
    for (const FrameCoupling& f : palm->frames) {
      o << "    <joint joint1=\"" << xml_attribute(f.joint)
        << "\" joint2=\"palm_servo\" polycoef=\"";
      for (size_t k = 0; k < f.coef.size(); ++k) o << (k ? " " : "") << xml_number(f.coef[k]);
      char buf[96];
      std::snprintf(buf, sizeof buf, "\"/> <!-- fold table within %.3g deg -->\n",
                    f.fit_error_rad * 180 / M_PI);
      o << buf;
    }
    o << "  </equality>\n";
  }
  o << "  <actuator>\n";
  for (const Tendon& t : d.tendons) {
    // Named after the finger, not its servo: two fingers may share a servo in a hand file, and
    // MuJoCo refuses repeated names. The servo is named in a comment.
    const std::string finger = t.name.substr(0, t.name.size() - std::string("_tendon").size());
    o << "    <position name=\"" << xml_attribute(finger) << "_flexor\" tendon=\""
      << xml_attribute(t.name) << "\" kp=\"" << xml_number(options.tendon_servo_kp_n_per_m)
      << "\" ctrllimited=\"true\" ctrlrange=\"" << xml_number(t.length_min_m) << " "
      << xml_number(t.length_max_m) << "\"";
    // A tendon only pulls: the force is limited to [0, stall torque / pulley radius].
    if (t.max_force_n > 0)
      o << " forcelimited=\"true\" forcerange=\"0 " << xml_number(t.max_force_n) << "\"";
    o << "/> <!-- servo " << xml_comment(t.servo);
    if (t.pulses_known) {
      char buf[192];
      std::snprintf(buf, sizeof buf, ": ctrl %s..%s = pulse %.1f..%.1f us",
                    xml_number(t.length_min_m).c_str(), xml_number(t.length_max_m).c_str(),
                    t.pulse_at_length_min_us, t.pulse_at_length_max_us);
      o << buf;
    }
    o << " -->\n";
  }
  if (palm) {
    o << "    <position name=\"palm_fold\" joint=\"palm_servo\" kp=\""
      << xml_number(options.palm_servo_kp_nm_per_rad) << "\" ctrllimited=\"true\" ctrlrange=\"0 "
      << xml_number(palm->servo_max_rad) << "\"/> <!-- servo " << xml_comment(palm->servo);
    if (palm->pulses_known) {
      char buf[192];
      std::snprintf(buf, sizeof buf, ": ctrl 0..%s = pulse %.1f..%.1f us",
                    xml_number(palm->servo_max_rad).c_str(), palm->pulse_wound_us,
                    palm->pulse_at_max_us);
      o << buf;
    }
    o << " -->\n";
  }
  // Frames of their own only for a palm that folds but has no coupling (no fold table).
  for (const Joint& j : d.joints)
    if (!palm && d.palm_fold_refusal.empty() && j.type == Joint::Type::kRevolute &&
        j.name.size() > 10 && j.name.compare(j.name.size() - 10, 10, "_abduction") == 0)
      o << "    <position name=\"" << xml_attribute(j.name) << "_servo\" joint=\""
        << xml_attribute(j.name) << "\" kp=\"" << xml_number(options.palm_servo_kp_nm_per_rad)
        << "\" ctrllimited=\"true\" ctrlrange=\"" << xml_number(j.lower_rad) << " "
        << xml_number(j.upper_rad) << "\"/>\n";
  o << "  </actuator>\n";
  o << "</mujoco>\n";
  return o.str();
}

}  // namespace foldhand::model::exporting
