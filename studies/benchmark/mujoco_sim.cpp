#include "studies/benchmark/mujoco_sim.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <stdexcept>

namespace foldhand::studies::benchmark {
namespace {

void warning_handler(const char* msg) {
  std::cerr << "foldhand benchmark: MuJoCo warning: " << msg << "\n";
}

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

}  // namespace

Sim make_sim(const std::string& xml) {
  Sim s;
  std::unique_ptr<mjModel, ModelDeleter> loaded = load_from_string(xml);
  mjModel* m = loaded.get();
  s.data.reset(mj_makeData(m));
  s.model = std::shared_ptr<const mjModel>(loaded.release(), ModelDeleter{});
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

Sim fork_sim(const Sim& s) {
  Sim f;
  f.model = s.model;
  f.data.reset(mj_makeData(s.model.get()));
  if (!f.data) throw std::runtime_error("grasp benchmark: MuJoCo could not allocate its data");
  f.obj_body = s.obj_body, f.obj_geom = s.obj_geom, f.obj_q = s.obj_q, f.obj_v = s.obj_v;
  f.table_geom = s.table_geom, f.hand_body = s.hand_body;
  std::copy(std::begin(s.arm_q), std::end(s.arm_q), std::begin(f.arm_q));
  std::copy(std::begin(s.arm_v), std::end(s.arm_v), std::begin(f.arm_v));
  f.hand_geom = s.hand_geom;
  f.palm_fold = s.palm_fold;
  f.frame_servos = s.frame_servos;
  return f;
}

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

}  // namespace foldhand::studies::benchmark
