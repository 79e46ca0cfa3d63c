// URDF and MJCF exports (model/export/), checked by the formats' own readers: urdfdom's parser
// (joints, limits, the kinematic tree, composed by hand here into forward kinematics) and MuJoCo
// (mj_loadXML, mj_fwdPosition, tendon lengths, mj_step). Both must put every fingertip and pad
// where foldhand's forward kinematics (model/kinematics/forward_kinematics.hpp) puts it, at random
// postures over the joints' ranges, to 1e-9 m.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>

#include "model/export/hand_description.hpp"
#include "model/export/mjcf_writer.hpp"
#include "model/export/palm_coupling.hpp"
#include "model/export/urdf_writer.hpp"
#include "model/hand/default_hand.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/kinematics/finger_chain.hpp"
#include "model/kinematics/forward_kinematics.hpp"
#include "model/palm/palm_table.hpp"
#include "model/statics/dorsal_spring.hpp"
#include "tests/support/cli_run.hpp"

namespace {

using namespace foldhand::model;
namespace ex = foldhand::model::exporting;
namespace fs = std::filesystem;

// The hands the exports are checked on: the built-in one and the examples with other thumbs,
// a tilted base axis and a different finger count.
std::vector<Hand> hands() {
  std::vector<Hand> h = {default_hand()};
  for (const char* f : {"tripod_thumb.yaml", "four_finger_three_joint.yaml"})
    h.push_back(load_hand_file(std::string(FOLDHAND_SOURCE_DIR) + "/examples/hands/" + f));
  Hand tilted = default_hand();
  tilted.fingers[1].base.axis = Eigen::Vector3d(0.3, -0.2, 1).normalized();
  tilted.fingers[2].mount.rpy_rad = Eigen::Vector3d(0.2, -0.1, 0.3);
  h.push_back(tilted);
  return h;
}

// A posture per finger within every joint's range: [φ, β, θ…] (FingerChain's layout).
std::vector<std::vector<double>> random_posture(const Hand& hand, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::vector<double>> q;
  std::vector<double> phi(hand.palm.frames.size());
  for (size_t f = 0; f < phi.size(); ++f) {
    const auto& fr = hand.palm.frames[f];
    phi[f] = fr.side == 0
                 ? 0
                 : fr.abduction_min_rad + u(rng) * (fr.abduction_max_rad - fr.abduction_min_rad);
  }
  for (size_t i = 0; i < hand.fingers.size(); ++i) {
    const Finger& fi = hand.fingers[i];
    std::vector<double> qi = {phi[static_cast<size_t>(hand.frame_index(fi.frame))],
                              fi.base.min_rad + u(rng) * (fi.base.max_rad - fi.base.min_rad)};
    for (const auto& p : fi.phalanges)
      qi.push_back(p.joint_min_rad + u(rng) * (p.joint_max_rad - p.joint_min_rad));
    q.push_back(qi);
  }
  return q;
}

std::string temp_file(const std::string& tag) {
  return (fs::temp_directory_path() / ("foldhand_export_" + tag + "_" + std::to_string(getpid())))
      .string();
}

// The hand's MJCF loaded by MuJoCo from a temporary file (removed again); null with `error` set
// when MuJoCo refuses it.
struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using MjModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
MjModelPtr load_mjcf(const ex::HandDescription& d, const std::string& tag, std::string& error,
                     const ex::PalmCoupling* palm = nullptr) {
  const std::string path = temp_file(tag) + ".xml";
  { std::ofstream(path) << ex::write_mjcf(d, "test", palm); }
  char err[1000] = "";
  MjModelPtr m(mj_loadXML(path.c_str(), nullptr, err, sizeof err));
  fs::remove(path);
  error = err;
  return m;
}

// Forward kinematics composed from the parsed URDF alone: from a link up to the root, each joint
// contributing its origin and, if it moves, a rotation about its axis by the joint's angle.
Eigen::Vector3d urdf_point(const urdf::ModelInterface& m, const std::string& link,
                           const std::map<std::string, double>& angle) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (urdf::LinkConstSharedPtr l = m.getLink(link); l && l->parent_joint;
       l = m.getLink(l->parent_joint->parent_link_name)) {
    const urdf::Joint& j = *l->parent_joint;
    const urdf::Pose& p = j.parent_to_joint_origin_transform;
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    step.translate(Eigen::Vector3d(p.position.x, p.position.y, p.position.z));
    step.rotate(Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z));
    if (j.type == urdf::Joint::REVOLUTE)
      step.rotate(Eigen::AngleAxisd(angle.at(j.name),
                                    Eigen::Vector3d(j.axis.x, j.axis.y, j.axis.z).normalized()));
    t = step * t;
  }
  return t.translation();
}

// The joint angles of one posture by the exported joint names.
std::map<std::string, double> named_angles(const Hand& hand,
                                           const std::vector<std::vector<double>>& q) {
  std::map<std::string, double> a;
  for (size_t i = 0; i < hand.fingers.size(); ++i) {
    const Finger& fi = hand.fingers[i];
    a[fi.frame + "_abduction"] = q[i][0];
    a[fi.name + "_base"] = q[i][1];
    for (size_t k = 0; k < fi.phalanges.size(); ++k)
      a[fi.name + "_j" + std::to_string(k + 1)] = q[i][2 + k];
  }
  return a;
}

TEST(Export, UrdfParsesWithTheHandsJointsAndLimits) {
  const Hand hand = default_hand();
  const ex::HandDescription d = ex::describe_hand(hand);
  const urdf::ModelInterfaceSharedPtr m = urdf::parseURDF(ex::write_urdf(d, "test"));
  ASSERT_TRUE(m) << "urdfdom refused the URDF";
  EXPECT_EQ(m->getRoot()->name, "base_link");  // massless, for KDL; the palm fixed to it
  EXPECT_EQ(m->getJoint("base_link_to_palm")->type, urdf::Joint::FIXED);
  EXPECT_EQ(m->getName(), "Folding_Hand__paper_default_");
  // 4 moving palm frames, then per finger its base and one joint per phalanx.
  int revolute = 0;
  for (const auto& [name, j] : m->joints_)
    if (j->type == urdf::Joint::REVOLUTE) ++revolute;
  int expected = 4;
  for (const auto& f : hand.fingers) expected += 1 + static_cast<int>(f.phalanges.size());
  EXPECT_EQ(revolute, expected);
  const auto thumb_frame = m->getJoint("thumb_abduction");
  ASSERT_TRUE(thumb_frame);
  EXPECT_DOUBLE_EQ(thumb_frame->limits->upper, hand.palm.frames[0].abduction_max_rad);
  EXPECT_DOUBLE_EQ(thumb_frame->axis.z, -1.0);  // thumb side: Rz(−φ)
  EXPECT_EQ(m->getJoint("middle_abduction")->type, urdf::Joint::FIXED);
  const auto j2 = m->getJoint("index_j2");
  ASSERT_TRUE(j2);
  EXPECT_DOUBLE_EQ(j2->limits->upper, hand.fingers[1].phalanges[1].joint_max_rad);
  EXPECT_DOUBLE_EQ(j2->parent_to_joint_origin_transform.position.y,
                   hand.fingers[1].phalanges[0].length_m);
  // Effort limits from the drives: a flexion joint its servo's stall force × moment arm.
  const auto& sv = hand.servos[static_cast<size_t>(hand.servo_index(hand.fingers[1].servo))];
  EXPECT_NEAR(j2->limits->effort,
              sv.stall_torque_nm / hand.fingers[1].tendon_pulley_radius_m *
                  hand.fingers[1].phalanges[1].tendon_moment_arm_m,
              1e-15);
  EXPECT_EQ(m->getJoint("index_base")->limits->effort, 0.0);  // passive
  EXPECT_GT(j2->limits->velocity, 0.0);
  // Masses follow the density: a phalanx box of ρ·w·l·t.
  const Phalanx& p = hand.fingers[1].phalanges[0];
  EXPECT_NEAR(m->getLink("index_p1")->inertial->mass, 1240 * p.width_m * p.length_m * p.thickness_m,
              1e-15);
}

TEST(Export, UrdfAndMujocoPutEveryTipAndPadWhereFoldhandDoes) {
  std::mt19937_64 rng(7);
  for (const Hand& hand : hands()) {
    const ex::HandDescription d = ex::describe_hand(hand);
    const urdf::ModelInterfaceSharedPtr um = urdf::parseURDF(ex::write_urdf(d, "test"));
    ASSERT_TRUE(um) << hand.name;
    std::string err;
    const MjModelPtr model = load_mjcf(d, "mjcf", err);
    ASSERT_TRUE(model) << hand.name << ": " << err;
    mjModel* mm = model.get();
    mjData* md = mj_makeData(mm);
    for (int trial = 0; trial < 20; ++trial) {
      const auto q = random_posture(hand, rng);
      const auto angle = named_angles(hand, q);
      for (const auto& [name, a] : angle) {
        const int id = mj_name2id(mm, mjOBJ_JOINT, name.c_str());
        if (id < 0) continue;  // the middle frame's joint is fixed
        md->qpos[mm->jnt_qposadr[id]] = a;
      }
      mj_fwdPosition(mm, md);  // kinematics, then tendon lengths
      for (size_t i = 0; i < hand.fingers.size(); ++i) {
        const Finger& fi = hand.fingers[i];
        const FingerChain c = make_finger_chain(hand, static_cast<int>(i));
        const FingerPose<double> pose = finger_pose(c, q[i].data());
        const Eigen::Vector3d tip = fingertip_position(c, q[i].data());
        const Eigen::Vector3d pad = pose.contact[c.n - 1];
        EXPECT_LT((urdf_point(*um, fi.name + "_tip", angle) - tip).norm(), 1e-9) << fi.name;
        EXPECT_LT((urdf_point(*um, fi.name + "_pad", angle) - pad).norm(), 1e-9) << fi.name;
        for (const auto& [site, want] :
             {std::pair{fi.name + "_tip", tip}, {fi.name + "_pad", pad}}) {
          const int s = mj_name2id(mm, mjOBJ_SITE, site.c_str());
          ASSERT_GE(s, 0) << site;
          const Eigen::Map<const Eigen::Vector3d> got(md->site_xpos + 3 * s);
          EXPECT_LT((got - want).norm(), 1e-9) << hand.name << " " << site;
        }
        // The flexor tendon's length is the servo's excursion Σ r_j θ_j.
        double excursion = 0;
        for (size_t k = 0; k < fi.phalanges.size(); ++k)
          excursion += fi.phalanges[k].tendon_moment_arm_m * q[i][2 + k];
        const int t = mj_name2id(mm, mjOBJ_TENDON, (fi.name + "_tendon").c_str());
        ASSERT_GE(t, 0);
        EXPECT_NEAR(md->ten_length[t], excursion, 1e-12) << fi.name;
      }
    }
    mj_deleteData(md);
  }
}

TEST(Export, MujocoCarriesTheSpringsLimitsAndServoForce) {
  const Hand hand = default_hand();
  const ex::HandDescription d = ex::describe_hand(hand);
  std::string err;
  const MjModelPtr model = load_mjcf(d, "springs", err);
  ASSERT_TRUE(model) << err;
  const mjModel* m = model.get();
  const Finger& index = hand.fingers[1];
  const int base = mj_name2id(m, mjOBJ_JOINT, "index_base");
  ASSERT_GE(base, 0);
  EXPECT_DOUBLE_EQ(m->jnt_stiffness[base], index.base.spring.rate_nm_per_rad);
  EXPECT_DOUBLE_EQ(m->jnt_range[2 * base + 1], index.base.max_rad);
  EXPECT_EQ(m->jnt_limited[base], 1);
  // The dorsal spring's line follows Eq. 3 over the joint's range to 5 % of the torque's span
  // (checked at 201 points, not the fit's 65), and its stated error is that deviation.
  const Phalanx& p = index.phalanges[0];
  const ex::Joint& j1 = *std::find_if(d.joints.begin(), d.joints.end(),
                                      [](const ex::Joint& j) { return j.name == "index_j1"; });
  double lo = 1e9, hi = -1e9, worst = 0;
  for (int k = 0; k <= 200; ++k) {
    const double g = p.joint_min_rad + (p.joint_max_rad - p.joint_min_rad) * k / 200;
    const double tau = dorsal_spring_torque(p.dorsal, g);
    lo = std::min(lo, tau);
    hi = std::max(hi, tau);
    worst =
        std::max(worst, std::abs(-j1.stiffness_nm_per_rad * (g - j1.spring_reference_rad) - tau));
  }
  EXPECT_GT(hi - lo, 0.0);
  EXPECT_LT(worst, 0.05 * (hi - lo));
  EXPECT_NEAR(j1.spring_fit_error_nm, worst, 0.01 * (hi - lo));
  const int jid = mj_name2id(m, mjOBJ_JOINT, "index_j1");
  EXPECT_DOUBLE_EQ(m->jnt_stiffness[jid], j1.stiffness_nm_per_rad);
  // The finger servo pulls its tendon with at most stall torque / pulley radius.
  const int a = mj_name2id(m, mjOBJ_ACTUATOR, "index_flexor");
  ASSERT_GE(a, 0);
  const auto& sv = hand.servos[static_cast<size_t>(hand.servo_index(index.servo))];
  EXPECT_NEAR(m->actuator_forcerange[2 * a + 1], sv.stall_torque_nm / index.tendon_pulley_radius_m,
              1e-12);
  EXPECT_EQ(m->actuator_forcerange[2 * a], 0.0);
}

// The MJCF simulates: gravity off, the index servo commanded to half its tendon range, the finger
// closes against its springs to near that length and nothing diverges.
TEST(Export, MujocoModelSimulatesAServoClosingAFinger) {
  const Hand hand = default_hand();
  const ex::HandDescription d = ex::describe_hand(hand);
  std::string err;
  const MjModelPtr model = load_mjcf(d, "sim", err);
  ASSERT_TRUE(model) << err;
  mjModel* m = model.get();
  m->opt.gravity[2] = 0;
  mjData* data = mj_makeData(m);
  const int a = mj_name2id(m, mjOBJ_ACTUATOR, "index_flexor");
  const int t = mj_name2id(m, mjOBJ_TENDON, "index_tendon");
  ASSERT_GE(a, 0);
  const double target = 0.5 * m->actuator_ctrlrange[2 * a + 1];
  data->ctrl[a] = target;
  for (int k = 0; k < 2000; ++k) mj_step(m, data);  // 4 s at MuJoCo's default 2 ms step
  for (int k = 0; k < m->nq; ++k) ASSERT_TRUE(std::isfinite(data->qpos[k])) << k;
  EXPECT_NEAR(data->ten_length[t], target, 0.05 * target);
  const int j1 = mj_name2id(m, mjOBJ_JOINT, "index_j1");
  EXPECT_GT(data->qpos[m->jnt_qposadr[j1]], 0.1);  // flexed
  mj_deleteData(data);
}

// With the palm coupling one actuator folds the palm. The quartics follow a fold table solved
// independently (37 rows; the fit used 41) to 1.5°, pass through its end rows, and in MuJoCo,
// the palm servo commanded to 45 % of its travel, every frame settles within 0.3° of its quartic
// (the equality holds) and so within 1.8° of the table.
TEST(Export, MujocoPalmFoldsWithOneServoAsTheFoldTable) {
  const Hand hand = default_hand();
  const ex::HandDescription d = ex::describe_hand(hand);
  const ex::PalmCoupling palm = ex::fit_palm_coupling(hand);
  ASSERT_EQ(palm.frames.size(), 4u);
  const PalmTable table = palm_fold_table(hand, 37);
  auto frame_of = [&](const ex::FrameCoupling& fc) {
    return static_cast<size_t>(hand.frame_index(fc.joint.substr(0, fc.joint.size() - 10)));
  };
  auto quartic = [](const ex::FrameCoupling& fc, double s) {
    double v = 0;
    for (size_t k = fc.coef.size(); k-- > 0;) v = v * s + fc.coef[k];
    return v;
  };
  constexpr double kDegree = M_PI / 180;
  for (const auto& fc : palm.frames)
    for (const auto& row : table.rows)
      EXPECT_NEAR(quartic(fc, row.servo_angle_rad), row.frame_angles_rad[frame_of(fc)],
                  1.5 * kDegree)
          << fc.joint << " at servo " << row.servo_angle_rad;
  for (const auto& fc : palm.frames) {
    EXPECT_NEAR(quartic(fc, 0), table.rows.front().frame_angles_rad[frame_of(fc)], 1e-9);
    EXPECT_NEAR(quartic(fc, palm.servo_max_rad), table.rows.back().frame_angles_rad[frame_of(fc)],
                1e-9);
  }
  std::string err;
  const MjModelPtr model = load_mjcf(d, "palm", err, &palm);
  ASSERT_TRUE(model) << err;
  mjModel* m = model.get();
  m->opt.gravity[2] = 0;
  mjData* data = mj_makeData(m);
  const int a = mj_name2id(m, mjOBJ_ACTUATOR, "palm_fold");
  ASSERT_GE(a, 0);
  const double s = 0.45 * palm.servo_max_rad;
  data->ctrl[a] = s;
  for (int k = 0; k < 3000; ++k) mj_step(m, data);
  const int servo = mj_name2id(m, mjOBJ_JOINT, "palm_servo");
  EXPECT_NEAR(data->qpos[m->jnt_qposadr[servo]], s, 1e-3);
  for (const auto& fc : palm.frames) {
    const int j = mj_name2id(m, mjOBJ_JOINT, fc.joint.c_str());
    ASSERT_GE(j, 0) << fc.joint;
    EXPECT_NEAR(data->qpos[m->jnt_qposadr[j]], quartic(fc, s), 0.3 * kDegree) << fc.joint;
  }
  mj_deleteData(data);
}

// Two fingers may share a servo in a hand file; the MJCF's actuators are named by finger, so
// MuJoCo still loads it.
TEST(Export, MujocoLoadsAHandWhoseFingersShareAServo) {
  Hand hand = default_hand();
  hand.fingers[4].servo = hand.fingers[3].servo;  // little on the ring's servo
  std::string err;
  const MjModelPtr model = load_mjcf(ex::describe_hand(hand), "shared", err);
  ASSERT_TRUE(model) << err;
  EXPECT_GE(mj_name2id(model.get(), mjOBJ_ACTUATOR, "little_flexor"), 0);
  EXPECT_GE(mj_name2id(model.get(), mjOBJ_ACTUATOR, "ring_flexor"), 0);
}

TEST(Export, CliWritesEitherFormatAndRefusesBadOptions) {
  using foldhand::testing::run_cli;
  const std::string out = temp_file("cli");
  auto r = run_cli("hand export --format urdf --out " + out + ".urdf");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(urdf::parseURDF(foldhand::testing::slurp(out + ".urdf")));
  // The header records the tool version and the hand's hash.
  EXPECT_NE(foldhand::testing::slurp(out + ".urdf").find(canonical_hand_sha256(default_hand())),
            std::string::npos);
  r = run_cli("hand export " + std::string(FOLDHAND_SOURCE_DIR) +
              "/examples/hands/tripod_thumb.yaml --format mjcf --out " + out + ".xml");
  ASSERT_EQ(r.status, 0) << r.out;
  char err[1000] = "";
  mjModel* m = mj_loadXML((out + ".xml").c_str(), nullptr, err, sizeof err);
  EXPECT_NE(m, nullptr) << err;
  if (m) mj_deleteModel(m);
  fs::remove(out + ".urdf");
  fs::remove(out + ".xml");
  for (const char* bad :
       {"--format sdf", "--format urdf --density-kg-m3 0", "--format urdf --density-kg-m3 inf"}) {
    r = run_cli(std::string("hand export ") + bad + " --out " + out + ".bad");
    EXPECT_EQ(r.status, 2) << bad << "\n" << r.out;
    EXPECT_FALSE(fs::exists(out + ".bad")) << bad;
  }
  EXPECT_NE(run_cli("hand export --format sdf").out.find("urdf or mjcf"), std::string::npos);
}

}  // namespace
