// The closed-form fingertip Jacobian (model/kinematics/analytic_jacobian.hpp) against the Jet
// Jacobian (model/kinematics/jacobian.hpp, itself checked against central differences in
// kinematics_test.cpp), and its position against fingertip_position, on every finger of the
// default hand and the variants (2, 3 and 4 phalanges), and on chains with random mounts,
// compliant-base axes and sides.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>
#include <set>

#include "model/hand/default_hand.hpp"
#include "model/kinematics/analytic_jacobian.hpp"
#include "model/kinematics/jacobian.hpp"
#include "tests/support/variant_hands.hpp"

using namespace foldhand::model;

namespace {

// Every finger with four phalanges (the proximal one split in three, same total length).
Hand four_phalanx_hand() {
  Hand h = default_hand();
  for (auto& f : h.fingers) {
    Phalanx a = f.phalanges[0], b = f.phalanges[0], c = f.phalanges[0];
    a.length_m *= 0.4;
    b.length_m *= 0.35;
    c.length_m *= 0.25;
    f.phalanges.erase(f.phalanges.begin());
    f.phalanges.insert(f.phalanges.begin(), {a, b, c});
    f.phalanges.resize(std::min<size_t>(f.phalanges.size(), kMaxPhalanges));
  }
  return h;
}

std::vector<std::pair<std::string, Hand>> hands() {
  std::vector<std::pair<std::string, Hand>> out{{"default", default_hand()},
                                                {"four phalanges", four_phalanx_hand()}};
  for (auto& v : foldhand::testing::folding_variants()) out.emplace_back(v.id, v.hand);
  out.emplace_back("fixed palm", foldhand::testing::variant_fixed_palm());
  return out;
}

// Postures well beyond the joint limits too: the closed form must hold everywhere.
std::array<double, kMaxDofs> random_posture(const FingerChain& c, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  std::array<double, kMaxDofs> q{};
  for (int i = 0; i < c.dofs(); ++i) q[static_cast<size_t>(i)] = u(rng);
  return q;
}

void expect_agrees(const FingerChain& c, const double* q, const std::string& label) {
  const PointJacobian jet = fingertip_jacobian(c, q);
  Eigen::Vector3d tip;
  PointJacobian analytic;
  fingertip_position_jacobian(c, q, tip, analytic);
  EXPECT_LT((analytic - jet).cwiseAbs().maxCoeff(), 1e-12) << label;
  EXPECT_LT((tip - fingertip_position(c, q)).cwiseAbs().maxCoeff(), 1e-15) << label;
  EXPECT_EQ(fingertip_jacobian_analytic(c, q), analytic) << label;
  for (int i = c.dofs(); i < kMaxDofs; ++i) EXPECT_EQ(analytic.col(i).norm(), 0.0) << label;
}

}  // namespace

TEST(AnalyticJacobian, MatchesJetJacobianOnEveryFingerOfEveryHand) {
  std::mt19937 rng(5);
  std::set<int> phalanx_counts, sides;
  for (const auto& [label, hand] : hands()) {
    for (size_t f = 0; f < hand.fingers.size(); ++f) {
      const FingerChain c = make_finger_chain(hand, static_cast<int>(f));
      phalanx_counts.insert(c.n);
      sides.insert(c.side);
      for (int trial = 0; trial < 200; ++trial) {
        const auto q = random_posture(c, rng);
        expect_agrees(c, q.data(), label + " / " + c.name);
      }
    }
  }
  EXPECT_EQ(phalanx_counts, (std::set<int>{2, 3, 4}));
  EXPECT_EQ(sides, (std::set<int>{-1, 0, 1}));
}

TEST(AnalyticJacobian, MatchesJetJacobianWithRandomMountsAndBaseAxes) {
  // The default hand's base axes are all the finger frame's z; a tilted axis and a rolled,
  // pitched and yawed mount exercise every Rodrigues term and the mount rotation.
  std::mt19937 rng(9);
  std::normal_distribution<double> nd(0, 1);
  const Hand h = four_phalanx_hand();
  for (int trial = 0; trial < 500; ++trial) {
    FingerChain c = make_finger_chain(h, trial % static_cast<int>(h.fingers.size()));
    c.n = 2 + trial % 3;
    c.base_axis = Eigen::Vector3d(nd(rng), nd(rng), nd(rng)).normalized();
    c.mount_rotation =
        Eigen::Quaterniond(nd(rng), nd(rng), nd(rng), nd(rng)).normalized().toRotationMatrix();
    c.mount_position = 0.05 * Eigen::Vector3d(nd(rng), nd(rng), nd(rng));
    c.side = trial % 3 - 1;
    const auto q = random_posture(c, rng);
    expect_agrees(c, q.data(), "trial " + std::to_string(trial));
  }
}
