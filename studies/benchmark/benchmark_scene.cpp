#include "studies/benchmark/benchmark_scene.hpp"

#include <cmath>
#include <stdexcept>

#include "model/io/text_format.hpp"

namespace foldhand::studies::benchmark {
namespace {

// Numbers in the scene: 10 significant digits; the keyframe's joint positions in full (17), so
// that the scene file starts exactly where the run started.
std::string num(double v) {
  return io::fmt("%.10g", v);
}
std::string num17(double v) {
  return io::fmt("%.17g", v);
}

std::string object_geom(const BenchmarkObject& o, double mu, const GraspProtocol& p) {
  std::string g = "<geom name=\"object_geom\" ";
  switch (o.shape) {
    case BenchmarkObject::Shape::kBox:
      g += "type=\"box\" size=\"" + num(o.size_m / 2) + " " + num(o.size_m / 2) + " " +
           num(o.size_m / 2) + "\"";
      break;
    case BenchmarkObject::Shape::kSphere:
      g += "type=\"sphere\" size=\"" + num(o.size_m / 2) + "\"";
      break;
    case BenchmarkObject::Shape::kCylinder:
      g += "type=\"cylinder\" size=\"" + num(o.size_m / 2) + " " + num(o.length_m / 2) + "\"";
      break;
  }
  // condim 4: torsional friction too, so a sphere held at a few points cannot spin freely about a
  // contact normal. The hand's μ (MuJoCo takes the larger of the two geoms' values). The object's
  // contact stiffness and impedance dominate every contact it makes (solmix 1000): see
  // GraspProtocol::contact_timeconst_s.
  g += " mass=\"" + num(o.mass_kg) + "\" friction=\"" + num(mu) +
       " 0.005 0.0001\" condim=\"4\" contype=\"1\" conaffinity=\"4\" rgba=\"0.85 0.3 0.2 1\" "
       "solmix=\"1000\" solref=\"" +
       num(p.contact_timeconst_s) + " 1\" solimp=\"0.95 0.99 0.001\"/>";
  return g;
}

}  // namespace

HandParts split_hand_mjcf(const std::string& x) {
  auto cut = [&](const std::string& from, const std::string& to, bool inclusive) {
    const size_t a = x.find(from);
    const size_t b = a == std::string::npos ? a : x.find(to, a);
    if (a == std::string::npos || b == std::string::npos)
      throw std::runtime_error("grasp benchmark: unexpected hand MJCF layout (no " + from + ")");
    return inclusive ? x.substr(a, b + to.size() - a)
                     : x.substr(a + from.size(), b - a - from.size());
  };
  HandParts p;
  // The provenance comment's text, to quote inside the scene's own comment (no "--" in XML
  // comments).
  p.header = cut("<!--", "-->", false);
  for (size_t k; (k = p.header.find("--")) != std::string::npos;) p.header.replace(k, 2, "- -");
  p.defaults = cut("<default>", "</default>", true);
  p.palm_body = cut("<worldbody>\n", "  </worldbody>", false);
  p.rest = cut("</worldbody>\n", "</mujoco>", false);
  return p;
}

double half_height(const BenchmarkObject& o) {
  return 0.5 * o.size_m;
}

Eigen::Quaterniond object_rest_quat(const BenchmarkObject& o, double yaw) {
  Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  // A cylinder lies on the table with its axis along the world x (the hand's x: across the
  // fingers, the way a hand takes a bottle lying on a bench).
  if (o.shape == BenchmarkObject::Shape::kCylinder)
    q = q * Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));
  return q;
}

std::string scene_xml(const HandParts& hp, const BenchmarkObject& o, double mu,
                      const GraspProtocol& p, const Eigen::Vector3d& object_pos,
                      const Eigen::Quaterniond& object_quat, const std::string& comment,
                      const std::vector<double>& key_qpos) {
  std::string s;
  s += "<!-- foldhand grasp benchmark scene (Table II, Sec. IV.A). " + comment +
       "\n     The hand as `foldhand hand export --format mjcf` writes it:\n     " + hp.header +
       "\n     The arm (slide arm_x, arm_y, arm_z, hinges arm_rx, arm_ry about the hand's base "
       "origin)\n     is moved kinematically by the benchmark; the table touches only the object. "
       "-->\n";
  s += "<mujoco model=\"foldhand grasp benchmark\">\n";
  s += "  <compiler angle=\"radian\" inertiafromgeom=\"true\"/>\n";
  // Elliptic friction cones with a high impratio: MuJoCo's recommended setting for grasping
  // (far less creep of a held object than pyramidal cones at the default impratio 1).
  s += "  <option timestep=\"" + num(p.timestep_s) +
       "\" gravity=\"0 0 -9.81\" cone=\"elliptic\" impratio=\"10\"/>\n";
  s += "  " + hp.defaults + "\n";
  s += "  <worldbody>\n";
  s += "    <light pos=\"0 0 1.5\" dir=\"0 0 -1\"/>\n";
  s += "    <geom name=\"table\" type=\"plane\" size=\"0.6 0.6 0.01\" friction=\"0.5 0.005 "
       "0.0001\" contype=\"4\" conaffinity=\"4\" rgba=\"0.6 0.6 0.65 1\"/>\n";
  s += "    <body name=\"object\" pos=\"" + num(object_pos.x()) + " " + num(object_pos.y()) + " " +
       num(object_pos.z()) + "\" quat=\"" + num(object_quat.w()) + " " + num(object_quat.x()) +
       " " + num(object_quat.y()) + " " + num(object_quat.z()) + "\">\n";
  s += "      <freejoint name=\"object_free\"/>\n";
  s += "      " + object_geom(o, mu, p) + "\n";
  s += "    </body>\n";
  s += "    <body name=\"arm\">\n";
  for (const char* j : {"x", "y", "z"})
    s += std::string("      <joint name=\"arm_") + j + "\" type=\"slide\" axis=\"" +
         (j[0] == 'x'   ? "1 0 0"
          : j[0] == 'y' ? "0 1 0"
                        : "0 0 1") +
         "\" armature=\"10\"/>\n";
  s += "      <joint name=\"arm_rx\" type=\"hinge\" axis=\"1 0 0\" armature=\"1\"/>\n";
  s += "      <joint name=\"arm_ry\" type=\"hinge\" axis=\"0 1 0\" armature=\"1\"/>\n";
  s += "      <geom name=\"arm_hub\" type=\"sphere\" size=\"0.005\" mass=\"0.05\" contype=\"0\" "
       "conaffinity=\"0\"/>\n";
  // Palm down: the hand frame turned 180° about x (hand z, the palmar side, points at the table).
  s += "      <body name=\"hand_mount\" quat=\"0 1 0 0\">\n";
  s += hp.palm_body;
  s += "      </body>\n";
  s += "    </body>\n";
  s += "  </worldbody>\n";
  s += hp.rest;
  if (!key_qpos.empty()) {
    s += "  <keyframe>\n    <key name=\"start\" qpos=\"";
    for (size_t k = 0; k < key_qpos.size(); ++k) s += (k ? " " : "") + num17(key_qpos[k]);
    s += "\"/>\n  </keyframe>\n";
  }
  s += "</mujoco>\n";
  return s;
}

}  // namespace foldhand::studies::benchmark
