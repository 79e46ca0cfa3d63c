// Forward kinematics at hand-computed poses of the default hand, and autodiff Jacobians against
// central finite differences.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "model/hand/default_hand.hpp"
#include "model/kinematics/forward_kinematics.hpp"
#include "model/kinematics/jacobian.hpp"

using namespace foldhand::model;

namespace {
constexpr double kDeg = M_PI / 180.0;
constexpr double kMm = 1e-3;

FingerChain chain(const char* name) {
  const Hand h = default_hand();
  return make_finger_chain(h, h.finger_index(name));
}

void expect_mm(const Eigen::Vector3d& p, double x, double y, double z) {
  EXPECT_NEAR(p.x(), x * kMm, 1e-12);
  EXPECT_NEAR(p.y(), y * kMm, 1e-12);
  EXPECT_NEAR(p.z(), z * kMm, 1e-12);
}
}  // namespace

// Default middle finger: mount (0, 88, 0) mm, phalanges 48 and 44 mm, thickness 15 mm.
TEST(ForwardKinematics, MiddleFingerStraight) {
  const FingerChain c = chain("middle");
  const double q[4] = {0, 0, 0, 0};
  expect_mm(fingertip_position(c, q), 0, 88 + 48 + 44, 0);
}

TEST(ForwardKinematics, MiddleFingerProximalAt90) {
  const FingerChain c = chain("middle");
  const double q[4] = {0, 0, 90 * kDeg, 0};  // the whole finger points palmar (+z)
  expect_mm(fingertip_position(c, q), 0, 88, 48 + 44);
}

TEST(ForwardKinematics, MiddleFingerBothAt90) {
  const FingerChain c = chain("middle");
  const double q[4] = {0, 0, 90 * kDeg, 90 * kDeg};  // distal phalanx points back (−y)
  expect_mm(fingertip_position(c, q), 0, 88 - 44, 48);
}

TEST(ForwardKinematics, CompliantBaseTurnsAboutPalmNormal) {
  const FingerChain c = chain("middle");
  const double q[4] = {0, 90 * kDeg, 0, 0};  // +90° about z takes +y to −x
  expect_mm(fingertip_position(c, q), -92, 88, 0);
}

TEST(ForwardKinematics, IndexFrameAbductionMovesAwayFromMiddle) {
  // Index mount (17, 86, 0) mm, phalanges 46 + 42 mm; φ = 90° turns by −90° about z:
  // (x, y) → (y, −x).
  const FingerChain c = chain("index");
  const double q[4] = {90 * kDeg, 0, 0, 0};
  expect_mm(fingertip_position(c, q), 86 + 88, -17, 0);
}

TEST(ForwardKinematics, ThumbOpposition) {
  // Thumb mount (12, 25, 6) mm, rpy (50°, 0, −175°) (R = Rz(yaw)·Ry(pitch)·Rx(roll)), phalanges
  // 40 + 32 + 28 = 100 mm. Straight, it points along R·y = (−cos 50° sin(−175°),
  // cos 50° cos(−175°), sin 50°): out of the palm (+z) and back towards the wrist (−y).
  const FingerChain c = chain("thumb");
  const double ca = std::cos(50 * kDeg), sa = std::sin(50 * kDeg);
  const double cy = std::cos(-175 * kDeg), sy = std::sin(-175 * kDeg);
  const double straight[5] = {0, 0, 0, 0, 0};
  expect_mm(fingertip_position(c, straight), 12 - 100 * ca * sy, 25 + 100 * ca * cy, 6 + 100 * sa);
  // θ1 = 90°: it points along its local z = R·z = (sin 50° sin(−175°), −sin 50° cos(−175°),
  // cos 50°): towards the fingers (+y) and palmar (+z), the opposition the old mount lacked.
  const double flexed[5] = {0, 0, 90 * kDeg, 0, 0};
  const Eigen::Vector3d tip = fingertip_position(c, flexed);
  expect_mm(tip, 12 + 100 * sa * sy, 25 - 100 * sa * cy, 6 + 100 * ca);
  EXPECT_GT(tip.y(), 0.025 + 0.07);
}

TEST(ForwardKinematics, ContactCandidatesOnThePalmarFace) {
  // Middle proximal phalanx: contact at 0.5·48 mm, 7.5 mm (half of 15 mm) palmar.
  const FingerChain c = chain("middle");
  const double q[4] = {0, 0, 0, 0};
  const FingerPose<double> pose = finger_pose(c, q);
  expect_mm(pose.contact[0], 0, 88 + 24, 7.5);
  EXPECT_NEAR((pose.contact_normal[0] - Eigen::Vector3d::UnitZ()).norm(), 0, 1e-15);
  // Distal: contact_at 0.7 of 44 mm, half thickness 7 mm.
  expect_mm(pose.contact[1], 0, 88 + 48 + 0.7 * 44, 7);
}

TEST(ForwardKinematics, FullPoseAgreesWithFastFingertip) {
  const Hand h = default_hand();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.5, 1.5);
  for (int f = 0; f < static_cast<int>(h.fingers.size()); ++f) {
    const FingerChain c = make_finger_chain(h, f);
    for (int trial = 0; trial < 20; ++trial) {
      double q[kMaxDofs];
      for (double& v : q) v = u(rng);
      EXPECT_NEAR((finger_pose(c, q).tip - fingertip_position(c, q)).norm(), 0, 1e-15);
    }
  }
}

TEST(Jacobian, AutodiffMatchesCentralDifferences) {
  const Hand h = default_hand();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.3, 1.6);
  for (int f = 0; f < static_cast<int>(h.fingers.size()); ++f) {
    const FingerChain c = make_finger_chain(h, f);
    for (int trial = 0; trial < 10; ++trial) {
      double q[kMaxDofs] = {0};
      for (int i = 0; i < c.dofs(); ++i) q[i] = u(rng);
      const PointJacobian jt = fingertip_jacobian(c, q);
      const double step = 1e-6;
      for (int i = 0; i < c.dofs(); ++i) {
        double qp[kMaxDofs], qm[kMaxDofs];
        std::copy(q, q + kMaxDofs, qp);
        std::copy(q, q + kMaxDofs, qm);
        qp[i] += step;
        qm[i] -= step;
        const Eigen::Vector3d fd =
            (fingertip_position(c, qp) - fingertip_position(c, qm)) / (2 * step);
        EXPECT_NEAR((jt.col(i) - fd).norm(), 0, 1e-8) << c.name << " dof " << i;
        for (int k = 0; k < c.n; ++k) {
          const Eigen::Vector3d fdk =
              (finger_pose(c, qp).contact[k] - finger_pose(c, qm).contact[k]) / (2 * step);
          EXPECT_NEAR((contact_jacobian(c, q, k).col(i) - fdk).norm(), 0, 1e-8);
        }
      }
      // Joints beyond a contact's phalanx do not move it (serial chain).
      for (int k = 0; k < c.n; ++k)
        for (int i = 3 + k; i < c.dofs(); ++i)
          EXPECT_EQ(contact_jacobian(c, q, k).col(i).norm(), 0.0);
    }
  }
}
