#pragma once
// One benchmark scene loaded into MuJoCo, with the ids the protocol needs, and what the protocol
// measures in it: the object's pose in the hand frame, its contacts, the fingers' joints.
// Internal to studies/benchmark (grasp_benchmark.cpp); MuJoCo is linked privately there.
#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "model/hand/hand.hpp"

namespace foldhand::studies::benchmark {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

// One object's scene loaded, with the ids the protocol needs. The model is shared and never
// written (mj_step reads it): sims forked from one step in parallel, each with its own data.
struct Sim {
  std::shared_ptr<const mjModel> model;
  std::unique_ptr<mjData, DataDeleter> data;
  int obj_body = -1, obj_geom = -1, obj_q = -1, obj_v = -1, table_geom = -1, hand_body = -1;
  int arm_q[5], arm_v[5];
  std::vector<char> hand_geom;
  int palm_fold = -1;
  std::vector<int> frame_servos;
};

// Loads the scene text (through MuJoCo's virtual file system: nothing is written to disk).
// Throws std::runtime_error when MuJoCo refuses it or a name the protocol needs is missing.
Sim make_sim(const std::string& xml);

// The same scene with fresh data of its own (the model shared): no XML compile, which is not
// known to be thread-safe.
Sim fork_sim(const Sim& s);

// The object's pose in the hand's base frame (palm frame b_h).
struct RelPose {
  Eigen::Vector3d p;
  Eigen::Matrix3d R;
};
RelPose relative_pose(const Sim& s);

// The angle (rad) of the rotation between two orientations.
double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

// The object's contacts: with the hand, with the table, and whether the hand penetrates it.
struct ContactState {
  bool hand = false, table = false, penetrating_hand = false;
};
ContactState contacts(const Sim& s);

// The flexion joints' qpos addresses and mid-range angles of a finger.
struct FingerIds {
  int flexor = -1;
  int pad_site = -1;
  std::vector<std::pair<int, double>> joints;  // qpos address, mid-range angle
};
std::vector<FingerIds> finger_ids(const Sim& s, const model::Hand& hand);

}  // namespace foldhand::studies::benchmark
