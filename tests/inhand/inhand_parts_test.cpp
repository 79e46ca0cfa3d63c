// The in-hand simulator's parts (model/inhand/): the state view's layout, the contact law
// against its closed forms, the templated dorsal-spring torque against the statics' double one
// and a finite difference, the no-grasp outcome's counts and reasons, and the grasp search's
// geometry (sphere_through) and normal-force pair (widest_margin_pair).
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <Eigen/QR>

#include <cmath>
#include <cstdio>
#include <regex>
#include <set>
#include <string>

#include "model/grasp/grasp_feasibility.hpp"
#include "model/hand/default_hand.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/inhand/contact_law.hpp"
#include "model/inhand/grasp_search.hpp"
#include "model/inhand/inhand_plot.hpp"
#include "model/inhand/inhand_simulation.hpp"
#include "model/inhand/state_view.hpp"
#include "model/statics/dorsal_spring.hpp"
#include "tests/inhand/no_grasp_counts.hpp"

namespace ih = foldhand::model::inhand;

// Every unknown has one slot and every slot one unknown: the named accessors tile the vector.
TEST(InHandParts, StateViewNamesEverySlotOnce) {
  ih::StateVector x{};
  const ih::StateView<double> v(x.data());
  std::set<const double*> seen;
  auto add = [&](const double& r) {
    EXPECT_TRUE(seen.insert(&r).second) << "slot " << (&r - x.data()) << " named twice";
  };
  for (int j = 0; j < 3; ++j) add(v.center(j));
  for (int j = 0; j < 3; ++j) add(v.rotation()[j]);
  for (int i = 0; i < ih::kF; ++i) {
    add(v.base(i));
    for (int k = 0; k < foldhand::model::kMaxPhalanges; ++k) {
      add(v.joint(i, k));
      EXPECT_EQ(&v.joint(i, k), v.joints(i) + k);
    }
    add(v.tension(i));
  }
  EXPECT_EQ(seen.size(), x.size());
  // The residual rows follow the same layout (one row per unknown).
  const ih::ResidualView<double> r(x.data());
  EXPECT_EQ(&r.base_torque(1), &v.base(1));
  EXPECT_EQ(&r.joint_torque(2, 3), &v.joint(2, 3));
  EXPECT_EQ(&r.tendon(0), &v.tension(0));
  // A Jet view reads the same slots.
  using J = ceres::Jet<double, 2>;
  std::array<J, ih::kEqVars> xj{};
  xj[static_cast<size_t>(&v.tension(2) - x.data())] = J(7.0);
  EXPECT_EQ(ih::StateView<const J>(xj.data()).tension(2).a, 7.0);
}

// Normal force: the softplus k_n w ln(1 + e^{δ/w}), k_n w ln 2 at δ = 0 and k_n δ deep in; the
// tangential spring k_t s_t inside the cone, capped at μ F_n far past it; the point on the sphere.
TEST(InHandParts, ContactLawMatchesItsClosedForms) {
  ih::ContactParams P;
  P.r = 0.03;
  P.k_n = 2000;
  P.k_t = 1000;
  P.mu = 0.8;
  const Eigen::Vector3d o(0, 0, 0.1);
  const double w[3] = {0, 0, 0};
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const double kw = P.k_n * ih::kContactWidth;
  // At δ = 0, anchor at the pad: no shear.
  const Eigen::Vector3d t0 = o + Eigen::Vector3d(P.r, 0, 0);
  auto c = ih::eval_contact(P, o, w, I, t0 - o, t0);
  EXPECT_NEAR(c.f_n, kw * std::log(2.0), 1e-12);
  EXPECT_NEAR(c.f_t.norm(), 0, 1e-15);
  EXPECT_NEAR((c.point - o).norm(), P.r, 1e-15);
  // 1 mm deep (δ/w = 200): k_n δ.
  const Eigen::Vector3d t1 = o + Eigen::Vector3d(P.r - 1e-3, 0, 0);
  c = ih::eval_contact(P, o, w, I, Eigen::Vector3d(P.r, 0, 0), t1);
  EXPECT_NEAR(c.f_n, P.k_n * 1e-3, 1e-12);
  EXPECT_NEAR((c.force + c.outward * c.f_n).norm(), 0, 1e-12);  // pushes the object away
  // Anchor 0.01 mm away along y: shear k_t s (ratio 0.0125 of the cone: the smooth cap is exact
  // to ~1e-16), along +y from the anchor to the pad.
  const Eigen::Vector3d a_small = Eigen::Vector3d(P.r, -1e-5, 0).normalized() * P.r;
  c = ih::eval_contact(P, o, w, I, a_small, t1);
  const Eigen::Vector3d s = t1 - (o + a_small);
  const Eigen::Vector3d s_t = s - c.outward * s.dot(c.outward);
  EXPECT_NEAR((c.f_t - P.k_t * s_t).norm(), 0, 1e-12);
  EXPECT_FALSE(c.saturated);
  // Anchor 10 mm away: past the cone by a ratio q = k_t|s_t|/(μ F_n) ≈ 6, sliding; the smooth
  // cap q/(1 + q⁸)^(1/8) is within q⁻⁸/8 of the sharp one, μ F_n.
  const Eigen::Vector3d a_far = Eigen::Vector3d(P.r, -1e-2, 0).normalized() * P.r;
  c = ih::eval_contact(P, o, w, I, a_far, t1);
  const Eigen::Vector3d s_far = t1 - (o + a_far);
  const double q = P.k_t * (s_far - c.outward * s_far.dot(c.outward)).norm() / (P.mu * c.f_n);
  ASSERT_GT(q, 3);
  EXPECT_LE(c.f_t.norm(), P.mu * c.f_n);
  EXPECT_NEAR(c.f_t.norm(), P.mu * c.f_n, P.mu * c.f_n * std::pow(q, -8) / 8 * 1.01);
  EXPECT_TRUE(c.saturated);
  // Stop plates: zero inside the range, k·overshoot against it outside.
  EXPECT_EQ(ih::stop_torque(2.0, -0.1, 0.1, 0.05), 0.0);
  EXPECT_DOUBLE_EQ(ih::stop_torque(2.0, -0.1, 0.1, 0.3), -0.4);
  EXPECT_DOUBLE_EQ(ih::stop_torque(2.0, -0.1, 0.1, -0.2), 0.2);
}

// One dorsal-spring torque for double and Jet: the Jet's value is the double API's (to an ulp:
// a Jet divides by multiplying with the reciprocal) and its derivative the central difference
// of it, on both branches of Eq. 3.
TEST(InHandParts, TemplatedDorsalTorqueIsTheStaticsOne) {
  const foldhand::model::Hand h = foldhand::model::default_hand();
  using J = ceres::Jet<double, 1>;
  int checked = 0;
  for (const auto& f : h.fingers)
    for (const auto& ph : f.phalanges) {
      const auto& s = ph.dorsal;
      const double gc = foldhand::model::dorsal_contact_angle(s);
      for (double g : {-0.2, 0.1, 0.5, gc - 0.05, gc + 0.05, 1.2, 1.5}) {
        const double d = foldhand::model::dorsal_spring_torque(s, g);
        const J j = foldhand::model::dorsal_spring_torque(s, J(g, 0));
        EXPECT_NEAR(j.a, d, 4e-16 * std::abs(d));
        const double hstep = 1e-7;
        const double fd = (foldhand::model::dorsal_spring_torque(s, g + hstep) -
                           foldhand::model::dorsal_spring_torque(s, g - hstep)) /
                          (2 * hstep);
        EXPECT_NEAR(j.v[0], fd, 1e-6 * (1 + std::abs(fd)));
        ++checked;
      }
    }
  EXPECT_GT(checked, 0);
}

// No grasp is an outcome with its counts, not an exception: on the hand whose thumb points along
// the fingers (examples/hands/thumb_along_fingers.yaml, the built-in hand until 0.3: its thumb
// never faces index and middle, model/inhand/README.md) the counts fall along the criteria to 0
// balanced, nothing is tried, and simulate_inhand's exception carries the same sentence (the
// second route).
TEST(InHandParts, NoGraspIsAnOutcomeWithItsCounts) {
  const foldhand::model::Hand h = foldhand::model::load_hand_file(
      std::string(FOLDHAND_SOURCE_DIR) + "/examples/hands/thumb_along_fingers.yaml");
  const ih::InHandOptions opt;
  const ih::InHandOutcome o = ih::run_inhand(h, {0.065, 0.011}, opt);
  ASSERT_FALSE(o.grasped());
  const ih::GraspSearchCounts& c = o.no_grasp.search;
  EXPECT_EQ(c.placements,
            2 * opt.grasp_grid_thumb * opt.grasp_grid_fingers * opt.grasp_grid_fingers);
  const int chain[] = {c.placements, c.touching,     c.clear_palm,
                       c.on_pads,    c.servo_margin, c.balanced};
  for (int i = 1; i < 6; ++i) EXPECT_LE(chain[i], chain[i - 1]) << i;
  EXPECT_EQ(c.balanced, 0);
  EXPECT_EQ(o.no_grasp.tried, 0);
  EXPECT_TRUE(o.no_grasp.losses.empty());
  EXPECT_EQ(c.friction_mu, h.contact.friction_mu);
  // The sentence states each count beside its criterion.
  const std::string m = o.no_grasp.message();
  EXPECT_EQ(m.rfind("no tripod fingertip grasp of a 65", 0), 0u) << m;
  const std::regex& counts = foldhand::testing::no_grasp_counts();
  std::smatch mc;
  ASSERT_TRUE(std::regex_search(m, mc, counts)) << m;
  const int stated[] = {std::stoi(mc[1]), std::stoi(mc[2]), std::stoi(mc[3]),
                        std::stoi(mc[4]), std::stoi(mc[6]), std::stoi(mc[7])};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(stated[i], chain[i]) << i << ": " << m;
  EXPECT_EQ(std::stoi(mc[5]), static_cast<int>(opt.pad_half_angle_deg));
  try {
    ih::simulate_inhand(h, {0.065, 0.011}, opt);
    ADD_FAILURE() << "simulate_inhand found a grasp run_inhand did not";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(m, e.what());
  }
  // Bad input is still refused as such.
  EXPECT_THROW(ih::run_inhand(h, {0.0, 0.011}, opt), std::invalid_argument);
}

// When no placement touches within the pad half-angle, the search says how far the nearest one
// is: its worst contact's angle to its pad normal, which is then the criterion's threshold. The
// placements do not depend on the half-angle, so a half-angle just above that angle lets at least
// one through and one just below lets none; the sentence states the angle. The 100 mm sphere on
// the tripod example (no grasp there: model/inhand/README.md).
TEST(InHandParts, NearestPadAngleIsThePadCriterionsThreshold) {
  const foldhand::model::Hand h = foldhand::model::load_hand_file(
      std::string(FOLDHAND_SOURCE_DIR) + "/examples/hands/tripod_thumb.yaml");
  ih::InHandOptions opt;
  const ih::InHandOutcome o = ih::run_inhand(h, {0.100, 0.100}, opt);
  ASSERT_FALSE(o.grasped());
  const ih::GraspSearchCounts& c = o.no_grasp.search;
  ASSERT_GT(c.clear_palm, 0);
  ASSERT_EQ(c.on_pads, 0);
  const double a = c.nearest_pad_angle_deg;
  ASSERT_GT(a, opt.pad_half_angle_deg);
  ASSERT_LT(a, 90.0);
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", a);
  EXPECT_NE(c.nearest_pad_finger, "");
  EXPECT_NE(
      o.no_grasp.message().find("the nearest has the " + c.nearest_pad_finger + "'s contact " +
                                std::string(text) + " deg off its pad normal"),
      std::string::npos)
      << o.no_grasp.message();
  // Just below and just above: only the on-pads count and what follows it move. The stage G
  // budget is kept small: a candidate let through need not be simulated for this.
  opt.solve_budget = 100;
  for (const double da : {-0.01, 0.01}) {
    opt.pad_half_angle_deg = a + da;
    const ih::InHandOutcome p = ih::run_inhand(h, {0.100, 0.100}, opt);
    const ih::GraspSearchCounts& q = p.no_grasp.search;
    ASSERT_FALSE(p.grasped()) << da;
    EXPECT_EQ(q.placements, c.placements);
    EXPECT_EQ(q.clear_palm, c.clear_palm);
    EXPECT_DOUBLE_EQ(q.nearest_pad_angle_deg, a);
    EXPECT_EQ(q.nearest_pad_finger, c.nearest_pad_finger);
    if (da < 0)
      EXPECT_EQ(q.on_pads, 0);
    else
      EXPECT_GE(q.on_pads, 1);
  }
}

// Candidates that exist but are lost in stage G: one reason per candidate tried (here every one
// gives up on a tiny solve budget); a Table III row without a grasp notes the outcome's message.
TEST(InHandParts, StageGLossesAreListedPerCandidate) {
  const foldhand::model::Hand h = foldhand::model::load_hand_file(
      std::string(FOLDHAND_SOURCE_DIR) + "/examples/hands/tripod_thumb.yaml");
  ih::InHandOptions opt;
  opt.solve_budget = 100;  // 50 solves for stage G
  const ih::InHandOutcome o = ih::run_inhand(h, {0.065, 0.011}, opt);
  ASSERT_FALSE(o.grasped());
  EXPECT_GT(o.no_grasp.search.balanced, 0);
  EXPECT_GE(o.no_grasp.tried, 1);
  ASSERT_EQ(o.no_grasp.losses.size(), static_cast<size_t>(o.no_grasp.tried));
  EXPECT_NE(o.no_grasp.losses.back().find("gave up after 50 equilibrium solves in stage G"),
            std::string::npos)
      << o.no_grasp.losses.back();
  const std::string m = o.no_grasp.message();
  EXPECT_NE(m.find("the " + std::to_string(o.no_grasp.tried) + " nearest mid-range tried"),
            std::string::npos)
      << m;
  const foldhand::model::Hand d = foldhand::model::default_hand();
  const auto objects = ih::table3_objects();
  const auto rows = ih::inhand_table3(d, opt);
  ASSERT_EQ(rows.size(), objects.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    const ih::InHandOutcome no = ih::run_inhand(d, objects[i].object, opt);
    ASSERT_FALSE(no.grasped()) << rows[i].name;
    EXPECT_EQ(rows[i].note, no.no_grasp.message());
    EXPECT_FALSE(rows[i].simulated);
  }
}

// sphere_through against the circle's own geometry: three points on a circle of radius ρ about
// c in the plane z = 0. A sphere of radius r > ρ has its two centres on the axis at ±√(r² − ρ²),
// each r from every point; a circle up to `slack` wider than the sphere gives the circumcentre
// alone; wider still, none.
TEST(InHandParts, SphereThroughThreePointsAndItsSlack) {
  const Eigen::Vector3d c(0.01, -0.02, 0.03);
  const double rho = 0.04;
  Eigen::Vector3d p[3];
  for (int k = 0; k < 3; ++k) {
    const double a = 0.3 + 2.1 * k;  // uneven spacing: not an equilateral triangle
    p[k] = c + rho * Eigen::Vector3d(std::cos(a), std::sin(a), 0);
  }
  Eigen::Vector3d out[2];
  ASSERT_EQ(ih::sphere_through(p[0], p[1], p[2], 0.05, out), 2);
  for (const Eigen::Vector3d& o : out) {
    EXPECT_NEAR(std::abs(o.z() - c.z()), std::sqrt(0.05 * 0.05 - rho * rho), 1e-12);
    for (const Eigen::Vector3d& q : p) EXPECT_NEAR((q - o).norm(), 0.05, 1e-12);
  }
  EXPECT_EQ(ih::sphere_through(p[0], p[1], p[2], rho - 0.5e-6, out), 0);  // no slack
  ASSERT_EQ(ih::sphere_through(p[0], p[1], p[2], rho - 0.5e-6, out, 1e-6), 1);
  EXPECT_NEAR((out[0] - c).norm(), 0, 1e-12);
  EXPECT_EQ(ih::sphere_through(p[0], p[1], p[2], rho - 2e-6, out, 1e-6), 0);
  EXPECT_EQ(ih::sphere_through(p[0], p[1], p[0] + 2 * (p[1] - p[0]), 0.05, out), 0);  // collinear
}

// widest_margin_pair on a tripod that balances by its normal forces alone: three contacts on the
// equator of a sphere, normals towards the centre. With μ = 0.01 (friction can cancel almost
// nothing) only pairs within ≈ 1 % of the normal-force balance f_0 u_0 + f_1 u_1 + f_2 u_2 = 0
// (solved here by hand) are feasible: the pair found is one (wrench_balance says so), none of
// the 6 × 6 grid the search used to try is, and the pair lies near the hand-solved one.
TEST(InHandParts, WidestMarginPairFindsTheNarrowBalance) {
  const Eigen::Vector3d o(0.0, 0.05, 0.06);
  const double r = 0.035, f_set = 1.96;
  const double ang[3] = {M_PI / 2, M_PI / 2 + 2.2, M_PI / 2 + 4.3};
  std::array<Eigen::Vector3d, ih::kF> t, u;
  for (int k = 0; k < 3; ++k) {
    t[k] = o + r * Eigen::Vector3d(std::cos(ang[k]), std::sin(ang[k]), 0);
    u[k] = (o - t[k]).normalized();
  }
  Eigen::Matrix<double, 3, 2> A;
  A << u[1], u[2];
  const Eigen::Vector2d exact = A.colPivHouseholderQr().solve(-f_set * u[0]);
  ASSERT_GT(exact.minCoeff(), 0);
  const double lo = 0.1 * f_set, hi = 3 * f_set, mu = 0.01;
  Eigen::Vector2d pair;
  ASSERT_TRUE(ih::widest_margin_pair(t, u, o, f_set, mu, lo, hi, pair));
  EXPECT_LT((pair - exact).norm(), 0.05 * exact.norm()) << pair.transpose();
  foldhand::model::grasp::FeasibilityOptions fo;
  fo.friction_mu = mu;
  auto feasible = [&](const Eigen::Vector2d& f) {
    std::vector<foldhand::model::grasp::LoadedContact> lc(3);
    for (int k = 0; k < 3; ++k) {
      lc[static_cast<size_t>(k)].position_m = t[k];
      lc[static_cast<size_t>(k)].normal = u[k];
      lc[static_cast<size_t>(k)].normal_force_n = k == 0 ? f_set : f[k - 1];
    }
    return foldhand::model::grasp::wrench_balance(lc, {}, o, fo).feasible;
  };
  EXPECT_TRUE(feasible(pair));
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b)
      EXPECT_FALSE(feasible({lo + (hi - lo) * a / 5, lo + (hi - lo) * b / 5})) << a << " " << b;
  // A degenerate tripod (two contacts at one point) leaves the friction undetermined: refused.
  t[2] = t[1], u[2] = u[1];
  EXPECT_FALSE(ih::widest_margin_pair(t, u, o, f_set, mu, lo, hi, pair));
}

// The plot legend names the sphere by its shortest round-trip numbers and, for a lost grasp, the
// palm fraction it was last held at (InHandResult::lost_past_palm_fraction).
TEST(InHandParts, SeriesLabelSaysWhereTheGraspWasLastHeld) {
  EXPECT_EQ(ih::inhand_series_label({0.065, 0.011}, true, 0.0), "65 mm, 11 g");
  EXPECT_EQ(ih::inhand_series_label({0.0655, 0.011}, false, 0.0381),
            "65.5 mm, 11 g (lost past palm 0.038)");
}
