#include "model/export/urdf_writer.hpp"

#include <cctype>
#include <cmath>
#include <sstream>

#include "model/export/xml_text.hpp"

namespace foldhand::model::exporting {
namespace {

// Joint speed limit written for every revolute joint: the hand file has no servo speeds.
constexpr double kVelocity = 10;  // rad/s, a placeholder

// A robot name tools accept everywhere (ROS parameter names, file names): letters, digits, _.
std::string identifier(const std::string& s) {
  std::string o;
  for (char c : s) o += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return o.empty() ? std::string("hand") : o;
}

void box_elements(std::ostringstream& o, const LinkBox& b) {
  const std::string origin =
      "<origin xyz=\"" + xml_vector(b.center_m) + "\" rpy=\"0 0 " + xml_number(b.yaw_rad) + "\"/>";
  const std::string geometry = "<geometry><box size=\"" + xml_vector(b.size_m) + "\"/></geometry>";
  o << "    <visual>" << origin << geometry << "</visual>\n";
  o << "    <collision>" << origin << geometry << "</collision>\n";
}

}  // namespace

std::string write_urdf(const HandDescription& d, const std::string& provenance) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n";
  o << "<!-- " << xml_comment(d.name) << ", written by foldhand (" << xml_comment(provenance)
    << ").\n"
    << "     SI units. Joint angles as in foldhand: <frame>_abduction = φ (Rz(−side·φ)),\n"
    << "     <finger>_base = β (compliant base), <finger>_jk = θ_k (flexion, about x).\n"
    << "     Not expressible in URDF, see the MJCF export: the base torsion springs, the dorsal\n"
    << "     springs (Eq. 3), the flexor tendons (length Σ r_j θ_j) and the palm's single servo\n"
    << "     (its frames' angles per servo angle: foldhand palm table). Joint effort limits from "
       "the\n"
    << "     servos (flexion: tendon force x moment arm; palm frames: the palm servo's stall "
       "torque;\n"
    << "     compliant bases 0, passive); velocity limits " << xml_number(kVelocity)
    << " rad/s are placeholders. Masses: solid boxes of " << xml_number(d.density_kg_m3)
    << " kg/m^3 [estimate]."
    << (d.palm_fold_refusal.empty() ? std::string()
                                    : "\n     The palm: " + xml_comment(d.palm_fold_refusal) + ".")
    << " -->\n";
  o << "<robot name=\"" << identifier(d.name) << "\">\n";
  // A massless root, as KDL (robot_state_publisher, MoveIt) wants: it ignores a root's inertia.
  o << "  <link name=\"base_link\"/>\n";
  o << "  <joint name=\"base_link_to_" << xml_attribute(d.root) << "\" type=\"fixed\">\n"
    << "    <parent link=\"base_link\"/><child link=\"" << xml_attribute(d.root) << "\"/>\n"
    << "    <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n  </joint>\n";
  auto link_open = [&](const std::string& name) {
    o << "  <link name=\"" << xml_attribute(name) << "\">\n";
  };
  for (const Link& l : d.links) {
    link_open(l.name);
    o << "    <inertial><origin xyz=\"" << xml_vector(l.box.center_m) << "\" rpy=\"0 0 "
      << xml_number(l.box.yaw_rad) << "\"/><mass value=\"" << xml_number(l.mass_kg)
      << "\"/><inertia ixx=\"" << xml_number(l.inertia_kg_m2(0, 0))
      << "\" ixy=\"0\" ixz=\"0\" iyy=\"" << xml_number(l.inertia_kg_m2(1, 1))
      << "\" iyz=\"0\" izz=\"" << xml_number(l.inertia_kg_m2(2, 2)) << "\"/></inertial>\n";
    box_elements(o, l.box);
    o << "  </link>\n";
  }
  for (const Site& s : d.sites) o << "  <link name=\"" << xml_attribute(s.name) << "\"/>\n";
  for (const Joint& j : d.joints) {
    const bool rev = j.type == Joint::Type::kRevolute;
    o << "  <joint name=\"" << xml_attribute(j.name) << "\" type=\"" << (rev ? "revolute" : "fixed")
      << "\">\n";
    o << "    <parent link=\"" << xml_attribute(j.parent) << "\"/><child link=\""
      << xml_attribute(j.child) << "\"/>\n";
    o << "    <origin xyz=\"" << xml_vector(j.origin_m) << "\" rpy=\"" << xml_vector(j.rpy_rad)
      << "\"/>\n";
    if (rev) {
      o << "    <axis xyz=\"" << xml_vector(j.axis) << "\"/>\n";
      // The format requires effort and velocity: effort from the drive (Joint::effort_nm),
      // velocity a placeholder (kVelocity, named in the header), the hand file has no speeds.
      o << "    <limit lower=\"" << xml_number(j.lower_rad) << "\" upper=\""
        << xml_number(j.upper_rad) << "\" effort=\"" << xml_number(j.effort_nm) << "\" velocity=\""
        << xml_number(kVelocity) << "\"/>\n";
    }
    o << "  </joint>\n";
  }
  for (const Site& s : d.sites) {
    o << "  <joint name=\"" << xml_attribute(s.name) << "_joint\" type=\"fixed\">\n";
    o << "    <parent link=\"" << xml_attribute(s.link) << "\"/><child link=\""
      << xml_attribute(s.name) << "\"/>\n";
    o << "    <origin xyz=\"" << xml_vector(s.position_m) << "\" rpy=\"0 0 0\"/>\n";
    o << "  </joint>\n";
  }
  o << "</robot>\n";
  return o.str();
}

}  // namespace foldhand::model::exporting
