// Eq. 4 (paper_eq4.hpp) against the virtual-work statics (finger_statics.hpp): equal where the
// theory says they must be, and the documented difference — the joint reactions — elsewhere.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "model/hand/default_hand.hpp"
#include "model/kinematics/forward_kinematics.hpp"
#include "model/statics/dorsal_spring.hpp"
#include "model/statics/finger_statics.hpp"
#include "model/statics/paper_eq4.hpp"

using namespace foldhand::model;

namespace {
constexpr double kDeg = M_PI / 180.0;
constexpr double kT = 5.0;  // N, the nominal tendon tension of the grasp analysis

Eigen::Vector2d normal_of(const PaperEq4& e, int k) {
  return Eigen::Vector2d(-std::sin(e.orientation[k]), std::cos(e.orientation[k]));
}

// The finger with the routing's moment arms r_eff,k(γ) in place of the constant r_k: the
// virtual-work statics of the same routing that Eq. 4 sees.
Finger with_routing_arms(Finger f, const PaperEq4& e) {
  for (int k = 0; k < e.n; ++k) f.phalanges[k].tendon_moment_arm_m = e.moment_arm[k];
  return f;
}

FingerStatics statics_of(const Hand& h, int finger, const Finger& model, const double* q) {
  Hand hh = h;
  hh.fingers[finger] = model;
  const FingerChain c = make_finger_chain(hh, finger);
  return finger_statics(model, c, q, finger_pose(c, q), kT);
}

// q = [φ, β, γ…] with γ uniform over each joint's range.
std::vector<double> random_posture(const Finger& f, std::mt19937& rng) {
  std::vector<double> q(2 + f.phalanges.size(), 0.0);
  for (size_t k = 0; k < f.phalanges.size(); ++k)
    q[2 + k] = std::uniform_real_distribution<double>(f.phalanges[k].joint_min_rad,
                                                      f.phalanges[k].joint_max_rad)(rng);
  return q;
}
}  // namespace

TEST(PaperEq4, RowsAreThePalmarComponentOfTheRoutingForces) {
  // The literal formula with our θ's equals the normal component of the vector sum of the line
  // forces on each phalanx, and the crossing segment's moment arm is r cos(γ/2) + s sin(γ/2).
  const Hand h = default_hand();
  std::mt19937 rng(11);
  for (int f = 0; f < 5; ++f)
    for (int trial = 0; trial < 20; ++trial) {
      const auto q = random_posture(h.fingers[f], rng);
      const PaperEq4 e = paper_eq4(h.fingers[f], q.data() + 2, kT);
      for (int k = 0; k < e.n; ++k) {
        EXPECT_TRUE(e.holes_clear);
        EXPECT_NEAR(e.force[k], e.net_force[k].dot(normal_of(e, k)), 1e-12);
        const double r = h.fingers[f].phalanges[k].tendon_moment_arm_m, g = q[2 + k];
        EXPECT_NEAR(e.moment_arm[k], r * std::cos(g / 2) + 2.0 * r * std::sin(g / 2), 1e-15);
      }
    }
}

TEST(PaperEq4, MomentsAboutEveryJointAreTheVirtualWorkTorques) {
  // The torque balance both formulations share: the moments of all tendon and spring forces on
  // phalanges k … n_i about joint k (the bearings' reactions included) are τ_k = T r_eff,k +
  // τ_dorsal,k (Eq. 3), the right-hand side of J_cᵀ f = τ.
  const Hand h = default_hand();
  std::mt19937 rng(12);
  for (int f = 0; f < 5; ++f)
    for (int trial = 0; trial < 20; ++trial) {
      const auto q = random_posture(h.fingers[f], rng);
      const PaperEq4 e = paper_eq4(h.fingers[f], q.data() + 2, kT);
      const FingerStatics s = statics_of(h, f, with_routing_arms(h.fingers[f], e), q.data());
      for (int k = 0; k < e.n; ++k) {
        const double tau =
            kT * e.moment_arm[k] + dorsal_spring_torque(h.fingers[f].phalanges[k].dorsal, q[2 + k]);
        EXPECT_NEAR(e.subchain_moment[k], tau, 1e-13) << "finger " << f << " joint " << k;
        EXPECT_NEAR(e.subchain_moment[k], s.joint_torque[k], 1e-13);
      }
    }
  // At γ = 0 the routing's moment arm is the model's r_k, so the torques are finger_statics' own.
  const double q0[5] = {0, 0, 0, 0, 0};
  const FingerChain c = make_finger_chain(h, 0);
  const FingerStatics s0 = finger_statics(h.fingers[0], c, q0, finger_pose(c, q0), kT);
  const PaperEq4 e0 = paper_eq4(h.fingers[0], q0 + 2, kT);
  for (int k = 0; k < e0.n; ++k) EXPECT_NEAR(e0.subchain_moment[k], s0.joint_torque[k], 1e-15);
}

TEST(PaperEq4, EqualsVirtualWorkOnTheDistalPhalanxAtItsCentreOfPressure) {
  // Virtual work gives f_n = τ_n / a_n for the last phalanx (J_c is lower triangular). With its
  // contact at a* = M_n / F_n — where the resultant of the forces Eq. 4 sums meets the contact
  // line — its joint carries no palmar force and f_n = F_n exactly. Checked on every finger and
  // on a one-phalanx finger (where this is the whole finger).
  Hand one = default_hand();
  one.fingers[2].phalanges.resize(1);
  std::mt19937 rng(13);
  int checked = 0;
  for (int variant = 0; variant < 2; ++variant) {
    const Hand& base = variant == 0 ? default_hand() : one;
    for (int f = variant == 0 ? 0 : 2; f < (variant == 0 ? 5 : 3); ++f)
      for (int trial = 0; trial < 40; ++trial) {
        const auto q = random_posture(base.fingers[f], rng);
        const PaperEq4 e = paper_eq4(base.fingers[f], q.data() + 2, kT);
        const int n = e.n - 1;
        if (!(e.force[n] > 1e-6)) continue;
        const double a = e.own_moment[n] / e.force[n];
        const double len = base.fingers[f].phalanges[n].length_m;
        if (!(a > 0.02 * len && a < len)) continue;
        Finger model = with_routing_arms(base.fingers[f], e);
        model.phalanges[n].contact_at = a / len;
        const FingerStatics s = statics_of(base, f, model, q.data());
        EXPECT_NEAR(s.contact_force[n], e.force[n], 1e-9 * std::max(1.0, e.force[n]))
            << "finger " << f << " n_i " << e.n;
        ++checked;
      }
  }
  EXPECT_GT(checked, 40);
}

TEST(PaperEq4, DiffersFromVirtualWorkByExactlyTheJointReactions) {
  // Phalanx k's full balance: f_k z_k = F⃗_k + B_{k+1} + R_k − R_{k+1}. Taking f from virtual
  // work and R_k from the force balance outward-in, the moment balance of every phalanx about
  // its joint closes: Newton–Euler with Eq. 4's forces plus the joint reactions is virtual work,
  // and f_k − F_k = (R_k − R_{k+1} + B_{k+1}) · z_k is what Eq. 4 leaves out.
  const Hand h = default_hand();
  std::mt19937 rng(14);
  for (int f = 0; f < 5; ++f)
    for (int trial = 0; trial < 20; ++trial) {
      const auto q = random_posture(h.fingers[f], rng);
      const PaperEq4 e = paper_eq4(h.fingers[f], q.data() + 2, kT);
      const Finger model = with_routing_arms(h.fingers[f], e);
      const FingerStatics s = statics_of(h, f, model, q.data());
      Eigen::Vector2d r_next = Eigen::Vector2d::Zero();  // R_{k+1}
      for (int k = e.n - 1; k >= 0; --k) {
        const Eigen::Vector2d z = normal_of(e, k);
        const Eigen::Vector2d b_next =
            k + 1 < e.n ? e.bearing_force[k + 1] : Eigen::Vector2d::Zero();
        const Eigen::Vector2d rk = r_next + s.contact_force[k] * z - e.net_force[k] - b_next;
        const Phalanx& p = model.phalanges[k];
        const double a = p.contact_at * p.length_m;
        const Eigen::Vector2d lever = e.joint[k + 1] - e.joint[k];
        const Eigen::Vector2d jr = b_next - r_next;  // at joint k+1, on phalanx k
        const double moment =
            e.own_moment[k] - s.contact_force[k] * a + (lever.x() * jr.y() - lever.y() * jr.x());
        EXPECT_NEAR(moment, 0.0, 1e-13) << "finger " << f << " phalanx " << k;
        EXPECT_NEAR(s.contact_force[k] - e.force[k], (rk - r_next + b_next).dot(z), 1e-12);
        r_next = rk;
      }
    }
}

TEST(PaperEq4, SeesNoTendonForceInAStraightFinger) {
  // Straight middle finger, dorsal springs off: the tendon is one straight line, so every θ of
  // Eq. 4 is 90° and F = 0 on both phalanges, while virtual work gives f_2 = T r_2 / a_2 =
  // 0.81 N (and f_1 < 0, ejection; see statics_test.cpp). Eq. 4 misses the moment, not a detail.
  Hand h = default_hand();
  for (auto& p : h.fingers[2].phalanges) p.dorsal.rate_n_per_m = 0;
  const double q[4] = {0, 0, 0, 0};
  const PaperEq4 e = paper_eq4(h.fingers[2], q + 2, kT);
  const FingerChain c = make_finger_chain(h, 2);
  const FingerStatics s = finger_statics(h.fingers[2], c, q, finger_pose(c, q), kT);
  for (int k = 0; k < 2; ++k) EXPECT_NEAR(e.force[k], 0.0, 1e-15);
  EXPECT_NEAR(s.contact_force[1], kT * 5.0 / 30.8, 1e-9);
}

TEST(PaperEq4, DisagreementOverTheJointRangesIsQuantified) {
  // Uniform postures of every finger of the default hand at T = 5 N, Eq. 4 on the routing against
  // virtual work with (a) the model's constant moment arms and (b) the routing's r_eff. What the
  // statics README says of them, each checked against its reason (bench_grasp's paper_eq4 benchmark
  // prints the README's percentages and quantiles):
  //  - the distal phalanx presses in both models at every posture: virtual work gives f_n =
  //    τ_n / a_n, and τ_n = T r_n + τ_dorsal(γ) ≥ T r_n + τ_dorsal(γ_max) > 0 (the spring
  //    stretches with flexion; r_eff ≥ r); Eq. 4's F_n is positive too (the README's claim,
  //    asserted), so the contact states differ only on proximal phalanges;
  //  - they do differ there: Eq. 4 leaves out the joint reactions, so some proximal state is
  //    not virtual work's, and |f − F| is of the order of the loads, not rounding;
  //  - r_eff / r = cos(γ/2) + 2 sin(γ/2) rises over the ranges (γ/2 < atan 2), so its largest
  //    excess is the closed form at γ_max.
  const Hand h = default_hand();
  std::mt19937 rng(15);
  for (int f = 0; f < 5; ++f) {
    const Phalanx& d = h.fingers[f].phalanges.back();
    ASSERT_GT(kT * d.tendon_moment_arm_m + dorsal_spring_torque(d.dorsal, d.joint_max_rad), 0.0)
        << "finger " << f;
  }
  long rows[2] = {0, 0}, proximal_disagree[2] = {0, 0}, large[2] = {0, 0};
  double arm_dev = 0, arm_dev_bound = 0;
  for (int f = 0; f < 5; ++f) {
    for (const Phalanx& p : h.fingers[f].phalanges)
      arm_dev_bound = std::max(
          arm_dev_bound, std::cos(p.joint_max_rad / 2) + 2.0 * std::sin(p.joint_max_rad / 2) - 1.0);
    for (int trial = 0; trial < 2000; ++trial) {
      const auto q = random_posture(h.fingers[f], rng);
      const PaperEq4 e = paper_eq4(h.fingers[f], q.data() + 2, kT);
      for (int v = 0; v < 2; ++v) {
        const FingerStatics s =
            statics_of(h, f, v == 0 ? h.fingers[f] : with_routing_arms(h.fingers[f], e), q.data());
        for (int k = 0; k < e.n; ++k) {
          const bool a = s.contact_force[k] > 1e-6, b = e.force[k] > 1e-6;
          ++rows[v];
          if (k == e.n - 1) {
            ASSERT_TRUE(a) << "virtual work, finger " << f << " trial " << trial;
            ASSERT_TRUE(b) << "Eq. 4, finger " << f << " trial " << trial;
          } else {
            proximal_disagree[v] += a != b;
          }
          large[v] += std::abs(s.contact_force[k] - e.force[k]) > 0.1 * kT;
        }
      }
      for (int k = 0; k < e.n; ++k)
        arm_dev =
            std::max(arm_dev, e.moment_arm[k] / h.fingers[f].phalanges[k].tendon_moment_arm_m - 1);
    }
  }
  for (int v = 0; v < 2; ++v) {
    EXPECT_GT(proximal_disagree[v], 0) << (v == 0 ? "constant r" : "routing r_eff");
    // More than a tenth of the rows differ by over 0.1 T: a difference of model, not of rounding.
    EXPECT_GT(large[v], rows[v] / 10) << (v == 0 ? "constant r" : "routing r_eff");
  }
  EXPECT_LE(arm_dev, arm_dev_bound + 1e-12);
  EXPECT_GT(arm_dev, arm_dev_bound - 0.01);  // 2000 uniform postures per finger reach near γ_max
}
