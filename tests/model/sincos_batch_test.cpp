// The batched trig of the grasp analysis's poses (model/workspace/sincos_batch.hpp) and
// finger_pose_from_trig (model/kinematics/forward_kinematics.hpp) against the scalar model:
// std::sin/std::cos within libmvec's documented 4 ulp, the scalar remainder exact; poses from
// the batch within 1e-15 of finger_pose on every finger of the default hand and of variants the
// suite builds (three-phalanx, six fingers, fixed palm), and bit-identical when the trig given
// is std::sin/std::cos (one pose implementation, two sources of trig).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "model/hand/default_hand.hpp"
#include "model/kinematics/forward_kinematics.hpp"
#include "model/workspace/sincos_batch.hpp"
#include "tests/support/variant_hands.hpp"

using namespace foldhand::model;

TEST(SincosBatch, WithinFourUlpOfLibm) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-7.0, 7.0);
  std::vector<double> x(1027), s(x.size()), c(x.size());  // 256 groups of four and 3 left over
  for (auto& v : x) v = U(rng);
  x[0] = 0.0;
  x[1] = -0.0;
  x[2] = M_PI / 2;
  sincos_batch(x.data(), x.size(), s.data(), c.data());
  for (size_t i = 0; i < x.size(); ++i) {
    const double rs = std::sin(x[i]), rc = std::cos(x[i]);
    const auto ulp = [](double v) { return std::nextafter(std::abs(v), 2.0) - std::abs(v); };
    EXPECT_LE(std::abs(s[i] - rs), 4 * ulp(rs)) << x[i];
    EXPECT_LE(std::abs(c[i] - rc), 4 * ulp(rc)) << x[i];
    if (i >= x.size() - 3) {
      EXPECT_EQ(s[i], rs);
      EXPECT_EQ(c[i], rc);
    }
  }
  std::printf("sincos batch: %s\n", sincos_batch_vectorised() ? "AVX2 + libmvec" : "scalar");
}

namespace {

void expect_poses_match(const Hand& hand, const char* label) {
  std::mt19937_64 rng(8);
  for (int f = 0; f < static_cast<int>(hand.fingers.size()); ++f) {
    const FingerChain ch = make_finger_chain(hand, f);
    std::uniform_real_distribution<double> frame(-0.6, 0.6), base(ch.base_min, ch.base_max);
    double worst = 0;
    for (int trial = 0; trial < 200; ++trial) {
      std::array<double, kMaxPhalanges + 2> q{};
      q[0] = frame(rng);
      q[1] = base(rng);
      for (int k = 0; k < ch.n; ++k) {
        std::uniform_real_distribution<double> joint(ch.joint_min[static_cast<size_t>(k)],
                                                     ch.joint_max[static_cast<size_t>(k)]);
        q[static_cast<size_t>(2 + k)] = joint(rng);
      }
      std::array<double, kPoseAngles> a{}, s{}, c{}, s_ref{}, c_ref{};
      finger_pose_angles(ch, q.data(), a.data());
      sincos_batch(a.data(), a.size(), s.data(), c.data());
      for (size_t i = 0; i < a.size(); ++i) {
        s_ref[i] = std::sin(a[i]);
        c_ref[i] = std::cos(a[i]);
      }
      const FingerPose<double> ref = finger_pose(ch, q.data());
      const FingerPose<double> batch = finger_pose_from_trig(ch, c.data(), s.data());
      const FingerPose<double> same = finger_pose_from_trig(ch, c_ref.data(), s_ref.data());
      EXPECT_EQ(same.tip, ref.tip) << label;
      EXPECT_EQ(same.base_axis, ref.base_axis) << label;
      for (int k = 0; k < ch.n; ++k) {
        EXPECT_EQ(same.contact[k], ref.contact[k]) << label;
        EXPECT_EQ(same.rotation[k], ref.rotation[k]) << label;
        worst = std::max(worst, (batch.contact[k] - ref.contact[k]).cwiseAbs().maxCoeff());
        worst = std::max(worst, (batch.rotation[k] - ref.rotation[k]).cwiseAbs().maxCoeff());
      }
      worst = std::max(worst, (batch.base_axis - ref.base_axis).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst, 1e-15) << label << " " << ch.name;
  }
}

}  // namespace

TEST(SincosBatch, PosesFromTheBatchMatchFingerPose) {
  expect_poses_match(default_hand(), "default");
  expect_poses_match(foldhand::testing::variant_three_phalanges(), "three_phalanges");
  expect_poses_match(foldhand::testing::variant_six_fingers(), "six_fingers");
  expect_poses_match(foldhand::testing::variant_fixed_palm(), "fixed_palm");
}
