// The dense palm solver (model/palm/palm_solver.hpp) against independent references: its
// Hessians against central differences of the Jet gradients, its QP against the KKT conditions,
// and the equilibria and fold tables against Ipopt (solve_palm_equilibrium_ipopt, tolerance
// 1e-14) on the default hand, the palm variants and random valid perturbations of the palm.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "model/hand/default_hand.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/palm/palm_equilibrium.hpp"
#include "model/palm/palm_solver.hpp"
#include "model/palm/palm_table.hpp"
#include "tests/model/palm_solver_check.hpp"
#include "tests/support/palm_variant_hands.hpp"

using namespace foldhand::model;
using foldhand::testing::expect_dense_matches_ipopt;

namespace {
constexpr double kDeg = M_PI / 180.0;

// Gradient of tendon t (or of the energy, t = −1) over the moving frames, by Jets.
PalmVec jet_gradient(const PalmGeometry& g, int t, const std::vector<double>& phi) {
  using J = ceres::Jet<double, kPalmSolverMaxFrames>;
  std::vector<J> p(g.frames.size());
  for (size_t j = 0; j < g.frames.size(); ++j) p[j] = J(phi[j]);
  for (size_t i = 0; i < g.moving.size(); ++i)
    p[static_cast<size_t>(g.moving[i])] = J(phi[static_cast<size_t>(g.moving[i])], int(i));
  const J v = t < 0 ? palm_spring_energy(g, p.data()) : tendon_length(g, t, p.data());
  return v.v.head(static_cast<int>(g.moving.size()));
}

std::vector<double> random_angles(const PalmGeometry& g, std::mt19937& rng) {
  std::vector<double> phi(g.frames.size(), 0.0);
  for (int j : g.moving) {
    std::uniform_real_distribution<double> u(g.frames[j].min, g.frames[j].max);
    phi[static_cast<size_t>(j)] = u(rng);
  }
  return phi;
}

// Central differences of the Jet gradient: an independent second derivative (O(h²) ≈ 1e-12
// truncation, rounding ≈ 1e-16/h ≈ 1e-10 relative).
PalmMat difference_hessian(const PalmGeometry& g, int t, const std::vector<double>& phi) {
  const int n = static_cast<int>(g.moving.size());
  PalmMat h(n, n);
  const double step = 1e-6;
  for (int i = 0; i < n; ++i) {
    std::vector<double> p = phi, m = phi;
    p[static_cast<size_t>(g.moving[static_cast<size_t>(i)])] += step;
    m[static_cast<size_t>(g.moving[static_cast<size_t>(i)])] -= step;
    h.col(i) = (jet_gradient(g, t, p) - jet_gradient(g, t, m)) / (2 * step);
  }
  return h;
}

std::vector<std::pair<std::string, Hand>> palm_hands() {
  return {{"default", default_hand()},
          {"three fingers", foldhand::testing::three_finger_hand()},
          {"six fingers", foldhand::testing::six_finger_hand()},
          {"reversed palm servo", foldhand::testing::reversed_palm_servo_hand()}};
}

}  // namespace

TEST(PalmSolver, HessiansMatchDifferencesOfJetGradients) {
  std::mt19937 rng(7);
  for (const auto& [label, hand] : palm_hands()) {
    const PalmGeometry g = make_palm_geometry(hand);
    for (int trial = 0; trial < 20; ++trial) {
      const std::vector<double> phi = random_angles(g, rng);
      const PalmMat he = palm_energy_hessian(g);
      EXPECT_LT((he - difference_hessian(g, -1, phi)).cwiseAbs().maxCoeff(), 1e-8) << label;
      for (size_t t = 0; t < g.tendons.size(); ++t) {
        const PalmMat hl = tendon_length_hessian(g, static_cast<int>(t), phi.data());
        const PalmMat hd = difference_hessian(g, static_cast<int>(t), phi);
        // Entries are ~1e-2 m/rad²; 1e-9 is 1e-7 relative.
        EXPECT_LT((hl - hd).cwiseAbs().maxCoeff(), 1e-9) << label << " tendon " << t;
        EXPECT_GT(hl.cwiseAbs().maxCoeff(), 1e-4) << label;  // not trivially zero
      }
    }
  }
}

TEST(PalmSolver, DenseQpSatisfiesKktConditions) {
  // Random strictly convex QPs with box rows and general rows, some rows duplicated (the closed
  // palm's dependent active set); the KKT conditions are sufficient for a convex QP's optimum.
  std::mt19937 rng(3);
  std::normal_distribution<double> nd(0, 1);
  int with_active = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 1 + trial % kPalmSolverMaxFrames;
    const int general = trial % 5;
    PalmMat r(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) r(i, j) = nd(rng);
    const PalmMat G = r * r.transpose() + 0.1 * PalmMat::Identity(n, n);
    PalmVec a(n);
    for (int i = 0; i < n; ++i) a[i] = 3 * nd(rng);
    const int rows = general + 2 * n + (trial % 3 == 0 ? 1 : 0);
    QpConstraints C = QpConstraints::Zero(n, rows);
    QpRowVec b(rows);
    for (int k = 0; k < general; ++k) {
      for (int i = 0; i < n; ++i) C(i, k) = nd(rng);
      b[k] = -std::abs(nd(rng));  // the origin is feasible
    }
    for (int i = 0; i < n; ++i) {  // −1 ≤ x_i ≤ 1
      C(i, general + 2 * i) = 1;
      b[general + 2 * i] = -1;
      C(i, general + 2 * i + 1) = -1;
      b[general + 2 * i + 1] = -1;
    }
    if (rows > general + 2 * n) {  // a copy of the first box row
      C.col(rows - 1) = C.col(general);
      b[rows - 1] = b[general];
    }
    PalmVec x;
    QpRowVec u;
    ASSERT_TRUE(solve_dense_qp(G, a, C, b, x, u)) << "trial " << trial;
    const PalmVec stationarity = G * x + a - C * u;
    EXPECT_LT(stationarity.cwiseAbs().maxCoeff(), 1e-10) << "trial " << trial;
    for (int k = 0; k < rows; ++k) {
      const double s = C.col(k).dot(x) - b[k];
      EXPECT_GE(s, -1e-12) << "trial " << trial << " row " << k;
      EXPECT_GE(u[k], 0.0) << "trial " << trial << " row " << k;
      EXPECT_LT(std::abs(u[k] * s), 1e-10) << "trial " << trial << " row " << k;
      with_active += u[k] > 0;
    }
  }
  EXPECT_GT(with_active, 400);  // the bounds and rows were binding, not decorative
}

TEST(PalmSolver, DenseQpReportsInfeasibleConstraints) {
  PalmMat G = PalmMat::Identity(2, 2);
  PalmVec a = PalmVec::Zero(2);
  QpConstraints C(2, 2);
  C << 1, -1, 0, 0;  // x0 ≥ 1 and −x0 ≥ 0
  QpRowVec b(2);
  b << 1, 0;
  PalmVec x;
  QpRowVec u;
  EXPECT_FALSE(solve_dense_qp(G, a, C, b, x, u));
}

TEST(PalmSolver, MatchesIpoptOnDefaultHand) {
  expect_dense_matches_ipopt(default_hand(), "default");
}

TEST(PalmSolver, MatchesIpoptOnThreeFingerPalm) {
  expect_dense_matches_ipopt(foldhand::testing::three_finger_hand(), "three fingers");
}

TEST(PalmSolver, MatchesIpoptOnSixFingerPalm) {
  expect_dense_matches_ipopt(foldhand::testing::six_finger_hand(), "six fingers");
}

TEST(PalmSolver, MatchesIpoptWithReversedPalmServo) {
  expect_dense_matches_ipopt(foldhand::testing::reversed_palm_servo_hand(), "reversed servo");
}

TEST(PalmSolver, MatchesIpoptOnRandomPalmPerturbations) {
  // Palm geometry, springs and stops moved at random within ranges the hand loader accepts.
  std::mt19937 rng(11);
  auto scale = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  for (int trial = 0; trial < 6; ++trial) {
    Hand h = default_hand();
    h.palm.hole_radius_l1_m *= scale(0.85, 1.15);
    h.palm.layer_offset_d_m *= scale(0.8, 1.2);
    h.palm.plate_thickness_b_m *= scale(0.8, 1.2);
    for (auto& f : h.palm.frames) {
      if (f.side == 0) continue;
      f.hole_angle_rad *= scale(0.8, 1.2);
      f.abduction_max_rad *= scale(0.85, 1.1);
    }
    for (auto& s : h.palm.springs) {
      s.spring.geometry.reset();  // a rate given directly, not derived from a wire
      s.spring.rate_nm_per_rad *= scale(0.7, 1.3);
      s.spring.unloaded_angle_rad *= scale(0.9, 1.1);
    }
    ASSERT_NO_THROW(validate_hand(h, "perturbed palm")) << "trial " << trial;
    expect_dense_matches_ipopt(h, "perturbation " + std::to_string(trial), 33);
  }
}

TEST(PalmSolver, IpoptAtItsOldToleranceIsWithinItsOwnError) {
  // Before issue 18 the table came from Ipopt at tolerance 1e-10. Its interior point ends a few
  // 1e-9 rad inside a stop the exact solution touches (1.4e-8 at most on the default hand), so the
  // new table moves by that much and no more; on a stop the dense solver is exactly on it.
  const Hand h = default_hand();
  const PalmGeometry g = make_palm_geometry(h);
  const PalmTable dense = palm_fold_table(h, 65);
  const PalmTable old = foldhand::testing::ipopt_fold_table(h, 65, 1e-10);
  double worst = 0;
  int on_stop = 0;
  for (size_t r = 0; r < dense.rows.size(); ++r)
    for (size_t j = 0; j < g.frames.size(); ++j) {
      const double a = dense.rows[r].frame_angles_rad[j];
      worst = std::max(worst, std::abs(a - old.rows[r].frame_angles_rad[j]));
      if (g.frames[j].side != 0 && (a == g.frames[j].min || a == g.frames[j].max)) ++on_stop;
    }
  EXPECT_LT(worst, 5e-8);
  EXPECT_GT(on_stop, 20);
}

TEST(PalmSolver, ClosedPalmAtZeroReleaseHoldsWithLeastTension) {
  // Release 0: every frame on its compression stop and the tendons at their closed length — the
  // degenerate active set (tendon and all stops). The reported tension is the least that holds
  // the frames there (palm_equilibrium.cpp), as with Ipopt.
  for (const auto& [label, hand] : palm_hands()) {
    const PalmGeometry g = make_palm_geometry(hand);
    const PalmState closed = closed_palm(g);
    const PalmEquilibrium eq = solve_palm_equilibrium(g, 0.0, &closed);
    const PalmEquilibrium ip = solve_palm_equilibrium_ipopt(g, 0.0, &closed, 1e-14);
    EXPECT_EQ(eq.solver, PalmSolver::kDenseSqp) << label;
    EXPECT_EQ(eq.state.frame_angles, closed.frame_angles) << label;
    for (size_t t = 0; t < g.tendons.size(); ++t) {
      EXPECT_GT(eq.tendon_tension_n[t], 0.1) << label;
      EXPECT_NEAR(eq.tendon_tension_n[t], ip.tendon_tension_n[t], 1e-7) << label;
    }
  }
}
