// The batched fingertips of the workspace sampler (model/workspace/fingertip_batch.hpp) against
// fingertip_position, the scalar model they must reproduce: on every finger of the default hand
// and of variants the suite builds (three-phalanx, six fingers, a fixed palm), with the frame
// angle drawn too (the folding state), counts that leave a scalar remainder.
#include <gtest/gtest.h>

#include <random>

#include "model/hand/default_hand.hpp"
#include "model/kinematics/forward_kinematics.hpp"
#include "model/workspace/fingertip_batch.hpp"
#include "tests/support/variant_hands.hpp"

using namespace foldhand::model;

namespace {

void expect_batch_matches_scalar(const Hand& hand, const char* label) {
  std::mt19937_64 rng(21);
  for (int f = 0; f < static_cast<int>(hand.fingers.size()); ++f) {
    const FingerChain c = make_finger_chain(hand, f);
    constexpr size_t kCount = 1003;  // 250 groups of four and 3 left over
    std::vector<double> q(kCount * kPostureStride, 0.0);
    std::uniform_real_distribution<double> frame(-0.6, 0.6);
    std::uniform_real_distribution<double> base(c.base_min - 0.1, c.base_max + 0.1);
    for (size_t i = 0; i < kCount; ++i) {
      double* qi = &q[i * kPostureStride];
      qi[0] = frame(rng);
      qi[1] = base(rng);
      for (int k = 0; k < c.n; ++k) {
        std::uniform_real_distribution<double> joint(c.joint_min[static_cast<size_t>(k)] - 0.2,
                                                     c.joint_max[static_cast<size_t>(k)] + 0.2);
        qi[2 + k] = joint(rng);
      }
    }
    std::vector<Eigen::Vector3d> out(kCount);
    fingertip_positions(c, q.data(), kCount, out.data());
    double worst = 0;
    for (size_t i = 0; i < kCount; ++i) {
      const Eigen::Vector3d ref = fingertip_position(c, &q[i * kPostureStride]);
      worst = std::max(worst, (out[i] - ref).cwiseAbs().maxCoeff());
      if (i >= kCount - 3) {
        EXPECT_EQ(out[i], ref) << "the scalar remainder is fingertip_position";
      }
    }
    // libmvec's sin/cos are within 4 ulp; the chain sums a few 0.05 m terms: ~1e-17 m.
    EXPECT_LT(worst, 1e-15) << label << " " << c.name;
  }
}

}  // namespace

TEST(FingertipBatch, MatchesTheScalarModelOnEveryFinger) {
  expect_batch_matches_scalar(default_hand(), "default");
  expect_batch_matches_scalar(foldhand::testing::variant_three_phalanges(), "three_phalanges");
  expect_batch_matches_scalar(foldhand::testing::variant_six_fingers(), "six_fingers");
  expect_batch_matches_scalar(foldhand::testing::variant_fixed_palm(), "fixed_palm");
  std::printf("fingertip batch: %s\n", fingertip_batch_vectorised() ? "AVX2 + libmvec" : "scalar");
}
