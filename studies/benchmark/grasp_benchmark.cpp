// Table II in MuJoCo: scene, protocol and scoring (see grasp_benchmark.hpp and README.md here).
#include "studies/benchmark/grasp_benchmark.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <memory>
#include <stdexcept>

#include "model/export/export_hand.hpp"
#include "model/io/input_error.hpp"
#include "model/palm/palm_folds.hpp"

namespace foldhand::studies::benchmark {
namespace {

constexpr double kDeg = M_PI / 180;
using Clock = std::chrono::steady_clock;

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}
std::string num17(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// Quintic smoothstep: position, velocity and acceleration continuous at both ends, so the
// prescribed arm motion starts and stops without an impulse.
double smooth(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (x * (6 * x - 15) + 10);
}

// Counter-based uniform numbers in [−1, 1] (splitmix64): the same seed gives the same start poses
// on every platform, independent of the standard library's distributions.
uint64_t splitmix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
double symmetric_unit(uint64_t seed, uint64_t a, uint64_t b, uint64_t c) {
  const uint64_t h = splitmix(splitmix(splitmix(splitmix(seed) ^ a) ^ b) ^ c);
  return 2.0 * static_cast<double>(h >> 11) * 0x1.0p-53 - 1.0;
}

// The exported hand MJCF cut into the pieces the scene reuses.
struct HandParts {
  std::string header;     // the provenance comment
  std::string defaults;   // <default> … </default>
  std::string palm_body;  // the contents of <worldbody>
  std::string rest;       // <tendon>, <equality>, <actuator> (without </mujoco>)
};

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

// The object's half extent along the vertical, as it lies on the table.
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

// The scene: table, object (free), the kinematic arm carrying the hand palm down.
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

void warning_handler(const char* msg) {
  std::cerr << "foldhand benchmark: MuJoCo warning: " << msg << "\n";
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

std::unique_ptr<mjModel, ModelDeleter> load_from_string(const std::string& xml) {
  mju_user_warning = warning_handler;  // never MuJoCo's log file in the working directory
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "foldhand_benchmark_scene.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("grasp benchmark: MuJoCo VFS refused the scene");
  const int i = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[i], xml.data(), xml.size());
  char err[1000] = "";
  std::unique_ptr<mjModel, ModelDeleter> m(mj_loadXML(name, vfs.get(), err, sizeof err));
  mj_deleteVFS(vfs.get());
  if (!m)
    throw std::runtime_error(std::string("grasp benchmark: MuJoCo refused the scene: ") + err);
  return m;
}

// One object's scene loaded, with the ids the protocol needs.
struct Sim {
  std::unique_ptr<mjModel, ModelDeleter> model;
  std::unique_ptr<mjData, DataDeleter> data;
  int obj_body = -1, obj_geom = -1, obj_q = -1, obj_v = -1, table_geom = -1, hand_body = -1;
  int arm_q[5], arm_v[5];
  std::vector<char> hand_geom;
  int palm_fold = -1;
  std::vector<int> frame_servos;
};

Sim make_sim(const std::string& xml) {
  Sim s;
  s.model = load_from_string(xml);
  mjModel* m = s.model.get();
  s.data.reset(mj_makeData(m));
  auto id = [&](mjtObj t, const std::string& n) {
    const int i = mj_name2id(m, t, n.c_str());
    if (i < 0) throw std::runtime_error("grasp benchmark: the scene has no " + n);
    return i;
  };
  s.obj_body = id(mjOBJ_BODY, "object");
  s.obj_geom = id(mjOBJ_GEOM, "object_geom");
  s.table_geom = id(mjOBJ_GEOM, "table");
  const int fj = id(mjOBJ_JOINT, "object_free");
  s.obj_q = m->jnt_qposadr[fj];
  s.obj_v = m->jnt_dofadr[fj];
  const char* arm[5] = {"arm_x", "arm_y", "arm_z", "arm_rx", "arm_ry"};
  for (int k = 0; k < 5; ++k) {
    const int j = id(mjOBJ_JOINT, arm[k]);
    s.arm_q[k] = m->jnt_qposadr[j];
    s.arm_v[k] = m->jnt_dofadr[j];
  }
  s.hand_body = id(mjOBJ_BODY, "hand_mount");
  s.hand_geom.assign(static_cast<size_t>(m->ngeom), 0);
  for (int g = 0; g < m->ngeom; ++g)
    for (int b = m->geom_bodyid[g]; b > 0; b = m->body_parentid[b])
      if (b == s.hand_body) s.hand_geom[static_cast<size_t>(g)] = 1;
  s.palm_fold = mj_name2id(m, mjOBJ_ACTUATOR, "palm_fold");
  for (int a = 0; a < m->nu; ++a) {
    const std::string n = mj_id2name(m, mjOBJ_ACTUATOR, a);
    if (n.size() > 16 && n.compare(n.size() - 16, 16, "_abduction_servo") == 0)
      s.frame_servos.push_back(a);
  }
  return s;
}

// The object's pose in the hand's base frame (palm frame b_h).
struct RelPose {
  Eigen::Vector3d p;
  Eigen::Matrix3d R;
};
RelPose relative_pose(const Sim& s) {
  const mjData* d = s.data.get();
  Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> Rh(d->xmat + 9 * s.hand_body);
  Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> Ro(d->xmat + 9 * s.obj_body);
  const Eigen::Vector3d ph(d->xpos + 3 * s.hand_body), po(d->xpos + 3 * s.obj_body);
  return {Rh.transpose() * (po - ph), Rh.transpose() * Ro};
}
double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const double c = std::clamp(0.5 * ((a.transpose() * b).trace() - 1), -1.0, 1.0);
  return std::acos(c);
}

struct ContactState {
  bool hand = false, table = false, penetrating_hand = false;
};
ContactState contacts(const Sim& s) {
  ContactState c;
  const mjData* d = s.data.get();
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& k = d->contact[i];
    const int other = k.geom1 == s.obj_geom ? k.geom2 : k.geom2 == s.obj_geom ? k.geom1 : -1;
    if (other < 0) continue;
    if (other == s.table_geom) c.table = true;
    if (s.hand_geom[static_cast<size_t>(other)]) {
      c.hand = true;
      if (k.dist < 0) c.penetrating_hand = true;
    }
  }
  return c;
}

// The flexion joints' qpos addresses and mid-range angles of a finger.
struct FingerIds {
  int flexor = -1;
  int pad_site = -1;
  std::vector<std::pair<int, double>> joints;  // qpos address, mid-range angle
};
std::vector<FingerIds> finger_ids(const Sim& s, const model::Hand& hand) {
  const mjModel* m = s.model.get();
  std::vector<FingerIds> out;
  for (const auto& f : hand.fingers) {
    FingerIds fi;
    fi.flexor = mj_name2id(m, mjOBJ_ACTUATOR, (f.name + "_flexor").c_str());
    fi.pad_site = mj_name2id(m, mjOBJ_SITE, (f.name + "_pad").c_str());
    for (size_t k = 0; k < f.phalanges.size(); ++k) {
      const int j = mj_name2id(m, mjOBJ_JOINT, (f.name + "_j" + std::to_string(k + 1)).c_str());
      if (j >= 0)
        fi.joints.push_back(
            {m->jnt_qposadr[j], 0.5 * (m->jnt_range[2 * j] + m->jnt_range[2 * j + 1])});
    }
    out.push_back(fi);
  }
  return out;
}

struct Timeline {
  double lift0, stage_start[3], stage_end[3], end;
};
Timeline timeline(const GraspProtocol& p) {
  Timeline t;
  t.lift0 = p.close_s + p.settle_s;
  t.stage_start[0] = t.lift0;
  t.stage_end[0] = t.lift0 + p.lift_s + p.hold_s;
  for (int k = 1; k < 3; ++k) {
    t.stage_start[k] = t.stage_end[k - 1];
    t.stage_end[k] = t.stage_start[k] + p.shake_s + p.rest_s;
  }
  t.end = t.stage_end[2];
  return t;
}

// The wrist's prescribed motion at time t: arm [x, y, z, rx, ry] about its start.
std::array<double, 5> arm_motion(const GraspProtocol& p, const Timeline& tl, double t) {
  std::array<double, 5> a{0, 0, 0, 0, 0};
  a[2] = p.lift_m * smooth((t - tl.lift0) / p.lift_s);
  const double ramp = std::min(0.25, p.shake_s / 4);
  for (int k = 1; k < 3; ++k) {
    const double tau = t - tl.stage_start[k];
    if (tau <= 0 || tau >= p.shake_s) continue;
    const double env = smooth(tau / ramp) * smooth((p.shake_s - tau) / ramp);
    a[2 + k] = p.shake_amplitude_rad * std::sin(2 * M_PI * p.shake_frequency_hz * tau) * env;
  }
  return a;
}

const char* kStageNames[3] = {"grasp", "shake x", "shake y"};

RunResult simulate_run(Sim& s, const std::vector<FingerIds>& fids, const std::vector<int>& config,
                       model::grasp::PalmMode palm, const BenchmarkObject& obj,
                       const GraspBenchmarkOptions& opt, int repeat, uint64_t run_key,
                       const HandParts& hp, double mu, const std::string& run_comment) {
  mjModel* m = s.model.get();
  mjData* d = s.data.get();
  const GraspProtocol& p = opt.protocol;
  const ScoreThresholds& th = opt.thresholds;
  RunResult r;
  r.repeat = repeat;
  r.offset_x_mm = opt.perturb_mm * symmetric_unit(opt.seed, run_key, repeat, 1);
  r.offset_y_mm = opt.perturb_mm * symmetric_unit(opt.seed, run_key, repeat, 2);
  r.yaw_deg = opt.perturb_yaw_deg * symmetric_unit(opt.seed, run_key, repeat, 3);

  // Where the object goes between the fingers: in the palm plane, the centroid of the
  // configuration's pads with every flexion joint at mid-range (the middle of the cage they
  // close); along the palm normal, as close to the palm as the open hand lets it (the hand is
  // lowered onto the object until nothing of it penetrates the object, then 1 mm more clearance).
  mj_resetData(m, d);
  for (int i : config)
    for (const auto& [q, mid] : fids[static_cast<size_t>(i)].joints) d->qpos[q] = mid;
  mj_kinematics(m, d);
  Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> Rh(d->xmat + 9 * s.hand_body);
  const Eigen::Vector3d ph(d->xpos + 3 * s.hand_body);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  int n = 0;
  for (int i : config)
    if (const int site = fids[static_cast<size_t>(i)].pad_site; site >= 0) {
      centroid += Rh.transpose() * (Eigen::Vector3d(d->site_xpos + 3 * site) - ph);
      ++n;
    }
  if (n > 0) centroid /= n;
  Eigen::Vector3d c(centroid.x() + 1e-3 * r.offset_x_mm, centroid.y() + 1e-3 * r.offset_y_mm, 0);
  const Eigen::Quaterniond q_obj = object_rest_quat(obj, r.yaw_deg * kDeg);
  const Eigen::Vector3d o(0, 0, half_height(obj) + 5e-4);
  // Hand frame → world: the 180° turn about x maps (x, y, z) to (x, −y, −z).
  auto place = [&](double cz) {
    mj_resetData(m, d);
    d->qpos[s.obj_q + 0] = o.x();
    d->qpos[s.obj_q + 1] = o.y();
    d->qpos[s.obj_q + 2] = o.z();
    d->qpos[s.obj_q + 3] = q_obj.w();
    d->qpos[s.obj_q + 4] = q_obj.x();
    d->qpos[s.obj_q + 5] = q_obj.y();
    d->qpos[s.obj_q + 6] = q_obj.z();
    d->qpos[s.arm_q[0]] = o.x() - c.x();
    d->qpos[s.arm_q[1]] = o.y() + c.y();
    d->qpos[s.arm_q[2]] = o.z() + cz;
    mj_fwdPosition(m, d);
  };
  c.z() = half_height(obj);
  for (int k = 0; k < 400; ++k, c.z() += 1e-3) {
    place(c.z());
    if (!contacts(s).penetrating_hand) break;
  }
  c.z() += 1e-3;
  place(c.z());
  for (int k = 0; k < 3; ++k) r.object_center_hand_mm[k] = 1e3 * c[k];
  const std::array<double, 3> arm0 = {d->qpos[s.arm_q[0]], d->qpos[s.arm_q[1]],
                                      d->qpos[s.arm_q[2]]};
  if (opt.keep_traces) {
    const std::vector<double> key(d->qpos, d->qpos + m->nq);
    r.scene_xml = scene_xml(hp, obj, mu, p, o, q_obj, run_comment, key);
  }

  const Timeline tl = timeline(p);
  for (int k = 0; k < 3; ++k) r.stage_start_s[static_cast<size_t>(k)] = tl.stage_start[k];
  r.stages.resize(3);
  for (int k = 0; k < 3; ++k) r.stages[static_cast<size_t>(k)].name = kStageNames[k];
  const long steps = std::lround(tl.end / p.timestep_s);
  const long trace_every = std::max(1L, std::lround(p.trace_interval_s / p.timestep_s));
  int stage = -1;
  RelPose stage_ref{}, lift_ref{};
  double no_contact_s = 0;
  bool fell = false;
  std::string fall_reason;
  const double palm_max = s.palm_fold >= 0 ? m->actuator_ctrlrange[2 * s.palm_fold + 1] : 0.0;
  for (long step = 0; step < steps && !fell; ++step) {
    const double t = static_cast<double>(step) * p.timestep_s;
    // Servos: the configuration's fingers close (tendon ctrl from open to the closed end of its
    // range; the force saturates at the servo's stall when the object stops the finger), the
    // others stay open.
    const double close = smooth(t / p.close_s);
    for (size_t i = 0; i < fids.size(); ++i) {
      const int a = fids[i].flexor;
      if (a < 0) continue;
      const bool in = std::find(config.begin(), config.end(), static_cast<int>(i)) != config.end();
      const double lo = m->actuator_ctrlrange[2 * a], hi = m->actuator_ctrlrange[2 * a + 1];
      d->ctrl[a] = in ? lo + close * (hi - lo) : lo;
    }
    const double release =
        palm == model::grasp::PalmMode::kFolding ? opt.palm_release_fraction * close : 0.0;
    if (s.palm_fold >= 0) d->ctrl[s.palm_fold] = release * palm_max;
    for (int a : s.frame_servos) {
      const double lo = m->actuator_ctrlrange[2 * a], hi = m->actuator_ctrlrange[2 * a + 1];
      d->ctrl[a] = lo + release * (hi - lo);
    }
    // The arm moves kinematically: position and velocity set every step.
    const auto a = arm_motion(p, tl, t);
    constexpr double h = 1e-6;
    const auto ap = arm_motion(p, tl, t + h), am = arm_motion(p, tl, t - h);
    for (int k = 0; k < 5; ++k) {
      d->qpos[s.arm_q[k]] =
          (k < 3 ? arm0[static_cast<size_t>(k)] : 0.0) + a[static_cast<size_t>(k)];
      d->qvel[s.arm_v[k]] = (ap[static_cast<size_t>(k)] - am[static_cast<size_t>(k)]) / (2 * h);
    }
    mj_step(m, d);
    bool finite = d->warning[mjWARN_BADQACC].number == 0;
    for (int k = 0; k < m->nq && finite; ++k) finite = std::isfinite(d->qpos[k]);
    if (!finite) {
      r.diverged = true;
      fell = true;
      fall_reason = "the simulation diverged (MuJoCo: bad acceleration)";
      break;
    }
    // Measurements from the kinematics of this step (xpos and contacts at time t).
    if (t + 1e-12 < tl.lift0) continue;
    const RelPose now = relative_pose(s);
    if (stage < 0) lift_ref = now;
    int st = 0;
    while (st < 2 && t + 1e-12 >= tl.stage_start[st + 1]) ++st;
    if (st != stage) {
      stage = st;
      stage_ref = now;
      no_contact_s = 0;
    }
    StageResult& sr = r.stages[static_cast<size_t>(stage)];
    if (stage == 0) r.object_rise_stage1_mm = 1e3 * (d->xpos[3 * s.obj_body + 2] - o.z());
    const double disp = 1e3 * (now.p - stage_ref.p).norm();
    const double rot = angle_between(stage_ref.R, now.R) / kDeg;
    sr.max_displacement_mm = std::max(sr.max_displacement_mm, disp);
    sr.max_rotation_deg = std::max(sr.max_rotation_deg, rot);
    const double from_grasp = 1e3 * (now.p - lift_ref.p).norm();
    const ContactState cs = contacts(s);
    if (opt.keep_traces && (step % trace_every) == 0)
      r.trace.push_back({t, from_grasp, angle_between(lift_ref.R, now.R) / kDeg});
    char why[160] = "";
    if (no_contact_s > th.contact_lost_s)
      std::snprintf(why, sizeof why, "dropped: no contact with the hand for %.2f s",
                    th.contact_lost_s);
    else if (from_grasp > th.fall_mm)
      std::snprintf(why, sizeof why, "dropped: %.0f mm from its place in the grasp (> %.0f mm)",
                    from_grasp, th.fall_mm);
    else if (cs.table && t > tl.lift0 + p.lift_s)
      std::snprintf(why, sizeof why, "dropped: back on the table");
    if (why[0]) {
      fell = true;
      fall_reason = why;
    }
  }
  // Scores: 2 held without visible motion, 1 visible motion (our middle case), 0 dropped or
  // violent; a stage after the drop scores 0.
  bool gone = false;
  for (int k = 0; k < 3; ++k) {
    StageResult& sr = r.stages[static_cast<size_t>(k)];
    char buf[200];
    if (gone) {
      sr.score = 0;
      sr.fell = true;
      sr.reason = "dropped in an earlier stage";
      continue;
    }
    if (fell && k == std::max(stage, 0)) {
      sr.score = 0;
      sr.fell = true;
      sr.reason = fall_reason;
      gone = true;
    } else if (sr.max_displacement_mm > th.violent_mm || sr.max_rotation_deg > th.violent_deg) {
      sr.score = 0;
      std::snprintf(buf, sizeof buf, "shaken violently: %.1f mm, %.1f° (> %.0f mm or %.0f°)",
                    sr.max_displacement_mm, sr.max_rotation_deg, th.violent_mm, th.violent_deg);
      sr.reason = buf;
    } else if (sr.max_displacement_mm > th.visible_mm || sr.max_rotation_deg > th.visible_deg) {
      sr.score = 1;
      std::snprintf(buf, sizeof buf, "held, visible motion: %.1f mm, %.1f° (> %.0f mm or %.0f°)",
                    sr.max_displacement_mm, sr.max_rotation_deg, th.visible_mm, th.visible_deg);
      sr.reason = buf;
    } else {
      sr.score = 2;
      std::snprintf(buf, sizeof buf, "held: %.1f mm, %.1f°", sr.max_displacement_mm,
                    sr.max_rotation_deg);
      sr.reason = buf;
    }
    r.total += sr.score;
  }
  return r;
}

struct PaperCell {
  const char* object;
  std::vector<std::string> names;
  double u, f;  // < 0: "/" (not tested)
};
// Table II: (1,5), (1,2,4), (1,2,3,4), (1,2,3,4,5) on the paper's numbering.
const std::vector<std::vector<std::string>>& paper_configs() {
  static const std::vector<std::vector<std::string>> c = {
      {"thumb", "little"},
      {"thumb", "index", "ring"},
      {"thumb", "index", "middle", "ring"},
      {"thumb", "index", "middle", "ring", "little"}};
  return c;
}
const char* kPaperLabels[4] = {"(1,5)", "(1,2,4)", "(1,2,3,4)", "(1,2,3,4,5)"};
// Rows cube, apple, sphere, bottle; per configuration U then F; −1 is the paper's "/".
constexpr double kPaperTable2[4][8] = {{-1, -1, 6, 6, 6, 6, -1, -1},
                                       {0, 6, 6, 6, 6, 6, 6, 6},
                                       {-1, -1, 2, 4, 6, 6, 6, 6},
                                       {-1, -1, 2, 4, 4, 6, 6, 6}};

std::optional<double> paper_score(const std::string& object, const std::vector<std::string>& names,
                                  model::grasp::PalmMode palm) {
  const char* objects[4] = {"cube", "apple", "sphere", "bottle"};
  std::vector<std::string> sorted = names;
  std::sort(sorted.begin(), sorted.end());
  for (int o = 0; o < 4; ++o) {
    if (object != objects[o]) continue;
    for (size_t c = 0; c < paper_configs().size(); ++c) {
      std::vector<std::string> pc = paper_configs()[c];
      std::sort(pc.begin(), pc.end());
      if (pc != sorted) continue;
      const double v = kPaperTable2[o][2 * c + (palm == model::grasp::PalmMode::kFolding)];
      if (v >= 0) return v;
    }
  }
  return std::nullopt;
}

}  // namespace

GraspProtocol GraspProtocol::quick() {
  GraspProtocol p;
  p.close_s = 0.6;
  p.settle_s = 0.2;
  p.lift_s = 0.5;
  p.hold_s = 1.0;
  p.shake_s = 1.0;
  p.rest_s = 0.2;
  return p;
}

GraspBenchmarkResult run_grasp_benchmark(const model::Hand& hand,
                                         const GraspBenchmarkOptions& options) {
  using model::grasp::PalmMode;
  const auto t_start = Clock::now();
  if (options.repeats < 1) throw InputError("", 0, "repeats", "at least 1 repeat");
  if (!(options.palm_release_fraction >= 0 && options.palm_release_fraction <= 1))
    throw InputError("", 0, "palm_release_fraction", "expected a fraction of the travel in [0, 1]");
  if (options.objects.empty()) throw InputError("", 0, "objects", "no objects to grasp");
  GraspBenchmarkResult res;
  res.hand_name = hand.name;
  res.objects = options.objects;
  res.options = options;
  res.options.progress = nullptr;

  // Columns: the paper's set by finger name (n/a when the hand lacks one), or the caller's.
  struct Column {
    std::string label;
    std::vector<int> fingers;
    std::vector<std::string> names;
    std::string not_applicable;
  };
  std::vector<Column> cols;
  if (options.configs.empty()) {
    for (size_t c = 0; c < paper_configs().size(); ++c) {
      Column col{kPaperLabels[c], {}, paper_configs()[c], ""};
      for (const auto& nm : col.names) {
        const int i = hand.finger_index(nm);
        if (i < 0 && col.not_applicable.empty())
          col.not_applicable = "the hand has no finger named " + nm;
        col.fingers.push_back(i);
      }
      if (!col.not_applicable.empty()) col.fingers.clear();
      std::sort(col.fingers.begin(), col.fingers.end());
      cols.push_back(col);
    }
  } else {
    for (const auto& f : options.configs) {
      Column col;
      std::vector<int> sorted = f;
      std::sort(sorted.begin(), sorted.end());
      col.fingers = sorted;
      col.label = "(";
      for (size_t k = 0; k < sorted.size(); ++k) {
        if (sorted[k] < 0 || sorted[k] >= static_cast<int>(hand.fingers.size()))
          throw InputError("", 0, "configs", "finger number out of range");
        col.label += (k ? "," : "") + std::to_string(sorted[k] + 1);
        col.names.push_back(hand.fingers[static_cast<size_t>(sorted[k])].name);
      }
      col.label += ")";
      cols.push_back(col);
    }
  }
  for (const auto& c : cols) {
    res.config_labels.push_back(c.label);
    res.config_names.push_back(c.names);
  }

  // The hand's MJCF once (the palm coupling solves the fold table: ≈ 0.5 s).
  const auto exported =
      model::exporting::export_hand(hand, model::exporting::ExportFormat::kMjcf, hand.name, "-");
  if (!exported.warning.empty()) std::cerr << "foldhand benchmark: " << exported.warning << "\n";
  const HandParts hp = split_hand_mjcf(exported.text);
  const double mu = hand.contact.friction_mu;

  for (size_t oi = 0; oi < options.objects.size(); ++oi) {
    const BenchmarkObject& obj = options.objects[oi];
    const Eigen::Vector3d o(0, 0, half_height(obj) + 5e-4);
    Sim sim =
        make_sim(scene_xml(hp, obj, mu, options.protocol, o, object_rest_quat(obj, 0), "", {}));
    const std::vector<FingerIds> fids = finger_ids(sim, hand);
    for (size_t ci = 0; ci < cols.size(); ++ci) {
      const Column& col = cols[ci];
      for (PalmMode pm : {PalmMode::kAdducted, PalmMode::kFolding}) {
        BenchmarkCell cell;
        cell.object = obj.name;
        cell.config_label = col.label;
        cell.fingers = col.fingers;
        cell.palm = pm;
        cell.paper_score = paper_score(obj.name, col.names, pm);
        cell.not_applicable = col.not_applicable;
        if (cell.not_applicable.empty())
          cell.not_applicable = model::grasp::configuration_not_applicable({col.fingers, pm}, hand);
        const char* pl = pm == PalmMode::kAdducted ? "U" : "F";
        if (!cell.not_applicable.empty()) {
          res.cells.push_back(cell);
          continue;
        }
        if (options.progress) options.progress(obj.name + " " + col.label + " " + pl);
        const auto t0 = Clock::now();
        double sum = 0;
        for (int rep = 1; rep <= options.repeats; ++rep) {
          // The same perturbations for U and F: the pair differs in the palm only.
          const uint64_t key = splitmix(oi * 1000003ull + ci);
          const std::string comment = "Object " + obj.name + ", configuration " + col.label +
                                      ", palm " + pl + ", repeat " + std::to_string(rep) +
                                      ", seed " + std::to_string(options.seed) +
                                      "; keyframe 'start' is this run's start pose.";
          RunResult run =
              simulate_run(sim, fids, col.fingers, pm, obj, options, rep, key, hp, mu, comment);
          sum += run.total;
          cell.runs.push_back(std::move(run));
        }
        cell.mean_score = sum / options.repeats;
        cell.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
        res.cells.push_back(std::move(cell));
      }
    }
  }
  res.wall_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  return res;
}

}  // namespace foldhand::studies::benchmark
