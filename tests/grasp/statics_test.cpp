// Finger statics and wrench balance against hand computations and finite differences.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "model/grasp/grasp_feasibility.hpp"
#include "model/hand/default_hand.hpp"
#include "model/kinematics/forward_kinematics.hpp"
#include "model/statics/dorsal_spring.hpp"
#include "model/statics/finger_statics.hpp"

using namespace foldhand::model;
using namespace foldhand::model::grasp;

namespace {
constexpr double kDeg = M_PI / 180.0;
}

TEST(DorsalSpring, Eq3BranchesMeetWithEqualValueAndSlopeAtContact) {
  const DorsalSpring s = default_hand().fingers[1].phalanges[0].dorsal;
  // Default: l = 6, 6 mm, r1 = 3 mm, α0 = 100°: γ_c = 2·acos(1/2) − 100° = 20°.
  EXPECT_NEAR(dorsal_contact_angle(s), 20 * kDeg, 1e-12);
  const double gc = dorsal_contact_angle(s), h = 1e-7;
  EXPECT_NEAR(dorsal_spring_length(s, gc - 1e-12), dorsal_spring_length(s, gc + 1e-12), 1e-12);
  const double slope_below = (dorsal_spring_length(s, gc) - dorsal_spring_length(s, gc - h)) / h;
  const double slope_above = (dorsal_spring_length(s, gc + h) - dorsal_spring_length(s, gc)) / h;
  EXPECT_NEAR(slope_below, s.bearing_radius_m, 1e-8);
  EXPECT_NEAR(slope_above, s.bearing_radius_m, 1e-8);
  // Straight branch at γ = 0 by the law of cosines: √(72 − 72 cos 100°) mm.
  EXPECT_NEAR(dorsal_spring_length(s, 0.0), std::sqrt(72 - 72 * std::cos(100 * kDeg)) * 1e-3,
              1e-15);
  // Wrapped branch at 90°: 2·√(36 − 9) + 3·(70° in rad) mm.
  EXPECT_NEAR(dorsal_spring_length(s, 90 * kDeg), (2 * std::sqrt(27.0) + 3 * 70 * kDeg) * 1e-3,
              1e-15);
}

TEST(FingerStatics, StraightFingerEjectsItsProximalPhalanx) {
  // Middle finger straight, dorsal springs off: J_cᵀ = [[a1, l1 + a2], [0, a2]] (hand-derived), so
  // f2 = T r2 / a2 and f1 = (T r1 − (l1 + a2) f2) / a1. With l1 = 48, a1 = 24, a2 = 0.7·44 = 30.8,
  // r1 = 6, r2 = 5 mm, T = 5 N: f2 = 0.81169 N, f1 = −1.41504 N < 0 → the proximal phalanx
  // leaves the object (the classical ejection of underactuated fingers).
  Hand h = default_hand();
  for (auto& p : h.fingers[2].phalanges) p.dorsal.rate_n_per_m = 0;
  const FingerChain c = make_finger_chain(h, 2);
  const double q[4] = {0, 0, 0, 0};
  const FingerStatics s = finger_statics(h.fingers[2], c, q, finger_pose(c, q), 5.0);
  const double f2 = 5.0 * 5.0 / 30.8;
  const double f1 = (5.0 * 6.0 - (48 + 30.8) * f2) / 24.0;
  EXPECT_NEAR(s.contact_force[1], f2, 1e-9);
  EXPECT_NEAR(s.contact_force[0], f1, 1e-9);
  EXPECT_FALSE(s.in_contact[0]);
  EXPECT_TRUE(s.in_contact[1]);
}

TEST(FingerStatics, ForcesSatisfyVirtualWorkByFiniteDifferences) {
  // τ_j = Σ_k f_k n_k · ∂c_k/∂θ_j, the derivative by central differences of the contact points.
  const Hand h = default_hand();
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.05, 1.5);
  for (int f = 0; f < 5; ++f) {
    const FingerChain c = make_finger_chain(h, f);
    for (int trial = 0; trial < 5; ++trial) {
      double q[6] = {0.2, 0.1, 0, 0, 0, 0};
      for (int k = 0; k < c.n; ++k) q[2 + k] = u(rng);
      const FingerPose<double> pose = finger_pose(c, q);
      const FingerStatics s = finger_statics(h.fingers[f], c, q, pose, 7.0);
      ASSERT_TRUE(s.solvable);
      for (int j = 0; j < c.n; ++j) {
        double qp[6], qm[6];
        std::copy(q, q + 6, qp);
        std::copy(q, q + 6, qm);
        qp[2 + j] += 1e-6;
        qm[2 + j] -= 1e-6;
        const auto pp = finger_pose(c, qp), pm = finger_pose(c, qm);
        double work = 0;
        for (int k = 0; k < c.n; ++k)
          work += s.contact_force[k] *
                  pose.contact_normal[k].dot((pp.contact[k] - pm.contact[k]) / 2e-6);
        EXPECT_NEAR(work, s.joint_torque[j], 1e-7) << "finger " << f << " joint " << j;
      }
    }
  }
}

TEST(FingerStatics, BaseTorqueDistributionSumsToOne) {
  const Hand h = default_hand();
  const FingerChain c = make_finger_chain(h, 1);
  const double q[4] = {0, 0.1, 1.2, 0.9};
  const auto pose = finger_pose(c, q);
  const FingerStatics s = finger_statics(h.fingers[1], c, q, pose, 5.0);
  EXPECT_NEAR(s.base_torque, -h.fingers[1].base.spring.rate_nm_per_rad * 0.1, 1e-15);
  const auto lambda = base_torque_distribution(pose, s, Eigen::Vector3d(0, 0.1, 0.05));
  double sum = 0;
  for (int k = 0; k < c.n; ++k) {
    EXPECT_GE(lambda[k], 0.0);
    sum += lambda[k];
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
}

namespace {
std::vector<LoadedContact> disc(int n, double r, std::vector<double> forces) {
  std::vector<LoadedContact> c;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    const Eigen::Vector3d p(r * std::cos(a), r * std::sin(a), 0);
    c.push_back({p, -p.normalized(), forces[static_cast<size_t>(i)], -1});
  }
  return c;
}
}  // namespace

TEST(WrenchBalance, SymmetricSqueezeNeedsNoFriction) {
  FeasibilityOptions o;
  o.friction_mu = 0;
  const auto f = wrench_balance(disc(3, 0.03, {2, 2, 2}), {}, Eigen::Vector3d::Zero(), o);
  EXPECT_TRUE(f.feasible);
  EXPECT_LT(f.residual_n, 1e-12);
}

TEST(WrenchBalance, UnequalAntipodalForcesNeedFrictionTheyCannotGet) {
  // Two antipodal contacts pushing 3 N and 1 N: the 2 N surplus lies along the normals, which
  // tangential friction cannot cancel at any μ.
  FeasibilityOptions o;
  o.friction_mu = 2.0;
  const auto f = wrench_balance(disc(2, 0.03, {3, 1}), {}, Eigen::Vector3d::Zero(), o);
  EXPECT_FALSE(f.feasible);
  EXPECT_NEAR(f.residual_n, 2.0, 1e-6);
}

TEST(WrenchBalance, FrictionBalancesAnUnevenTriangleOnlyWhenLargeEnough) {
  // Contacts at 0°, 120°, 240° pushing 1, 2, 2 N: the normal forces leave 1 N towards the weak
  // contact. Zero net torque forces equal and opposite friction s at the two strong contacts, and
  // the force balance gives 2·s·sin 60° = 1 N, s = 0.577 N ≤ μ·2 N ⇔ μ ≥ 1/(2√3) = 0.2887
  // (hand computation).
  FeasibilityOptions lo, hi;
  lo.friction_mu = 0.2;
  hi.friction_mu = 0.4;
  const auto contacts = disc(3, 0.03, {1, 2, 2});
  EXPECT_FALSE(wrench_balance(contacts, {}, Eigen::Vector3d::Zero(), lo).feasible);
  EXPECT_TRUE(wrench_balance(contacts, {}, Eigen::Vector3d::Zero(), hi).feasible);
}

namespace {
// Random contact sets around an object at the origin, normals roughly inwards, with a base joint
// per "finger" carrying a random spring torque: a mix of feasible and infeasible balances.
struct RandomBalance {
  std::vector<LoadedContact> contacts;
  std::vector<BaseJoint> bases;
};
RandomBalance random_balance(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1), f(0.1, 3);
  RandomBalance rb;
  const int fingers = 2 + static_cast<int>(rng() % 4);
  for (int i = 0; i < fingers; ++i) {
    rb.bases.push_back({Eigen::Vector3d(u(rng), u(rng), -1) * 0.05,
                        Eigen::Vector3d(u(rng), u(rng), 1).normalized(), 0.002 * u(rng)});
    const int n = 1 + static_cast<int>(rng() % 3);
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d p = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized() * 0.03;
      const Eigen::Vector3d nrm =
          (-p.normalized() + 0.5 * Eigen::Vector3d(u(rng), u(rng), u(rng))).normalized();
      rb.contacts.push_back({p, nrm, f(rng), i});
    }
  }
  return rb;
}
}  // namespace

TEST(WrenchBalance, ClosedFormBoundNeverExceedsTheResidual) {
  // wrench_residual_lower_bound is a necessary condition for feasibility (the grasp workspace
  // rejects on it): it must never exceed the residual wrench_balance reaches, and in particular
  // never reject a balance wrench_balance accepts.
  std::mt19937 rng(21);
  FeasibilityOptions o;
  o.friction_mu = 0.5;
  int rejected = 0, feasible = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const RandomBalance rb = random_balance(rng);
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& lc : rb.contacts) c += lc.position_m;
    c /= static_cast<double>(rb.contacts.size());
    const auto fz = wrench_balance(rb.contacts, rb.bases, c, o);
    const double bound = wrench_residual_lower_bound(rb.contacts, rb.bases, c, o);
    EXPECT_LE(bound, fz.residual_n * (1 + 1e-9) + 1e-15) << "trial " << trial;
    if (bound > o.tolerance * fz.total_normal_n) {
      ++rejected;
      EXPECT_FALSE(fz.feasible);
    }
    feasible += fz.feasible;
  }
  EXPECT_GT(rejected, 300);  // the bound does reject
  EXPECT_GT(feasible, 10);   // and the set is not all hopeless
  // Antipodal 3 N vs 1 N: the force surplus is along the normals, the bound is exact.
  o.friction_mu = 2.0;
  EXPECT_NEAR(wrench_residual_lower_bound(disc(2, 0.03, {3, 1}), {}, Eigen::Vector3d::Zero(), o),
              2.0, 1e-12);
}

TEST(WrenchBalance, DualCertificateStopKeepsEveryVerdict) {
  std::mt19937 rng(22);
  FeasibilityOptions full, fast;
  full.friction_mu = fast.friction_mu = 0.5;
  fast.stop_when_certified_infeasible = true;
  int certified = 0, iterations_full = 0, iterations_fast = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const RandomBalance rb = random_balance(rng);
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& lc : rb.contacts) c += lc.position_m;
    c /= static_cast<double>(rb.contacts.size());
    const auto a = wrench_balance(rb.contacts, rb.bases, c, full);
    const auto b = wrench_balance(rb.contacts, rb.bases, c, fast);
    EXPECT_EQ(a.feasible, b.feasible) << "trial " << trial;
    if (b.certified_infeasible) {
      ++certified;
      EXPECT_FALSE(a.feasible);
    } else {
      EXPECT_EQ(a.residual_n, b.residual_n);  // same iterates until a certificate
    }
    iterations_full += a.iterations;
    iterations_fast += b.iterations;
  }
  EXPECT_GT(certified, 100);
  EXPECT_LT(iterations_fast, iterations_full);
}
