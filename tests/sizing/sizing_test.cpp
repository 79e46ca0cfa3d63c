// Spring/tendon sizing (optimize/sizing): optimality against closed forms and an independent KKT
// check, constraints recomputed with the double model functions, proximal-first closing simulated
// with the statics, Jet derivatives against central differences, infeasibility reporting,
// determinism and the sized hand as valid input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "model/hand/default_hand.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/kinematics/finger_chain.hpp"
#include "model/kinematics/forward_kinematics.hpp"
#include "model/statics/dorsal_spring.hpp"
#include "model/statics/finger_statics.hpp"
#include "optimize/sizing/sizing.hpp"

namespace {

using namespace foldhand;
using namespace foldhand::optimize::sizing;

bool has(const std::vector<std::string>& v, const std::string& s) {
  for (const auto& x : v)
    if (x == s) return true;
  return false;
}

// Eq. 3 by hand (independent of model/statics/dorsal_spring.hpp) for an angle past γ_c: two
// tangents and the arc, dl/dγ = r1; torque per unit rate u = −(l − l0)·r1.
double u_wrapped(const model::DorsalSpring& s, double gamma) {
  const double r = s.bearing_radius_m;
  const double gc =
      std::acos(r / s.anchor_proximal_m) + std::acos(r / s.anchor_distal_m) - s.alpha0_rad;
  EXPECT_GT(gamma, gc);
  const double l = std::sqrt(s.anchor_proximal_m * s.anchor_proximal_m - r * r) +
                   std::sqrt(s.anchor_distal_m * s.anchor_distal_m - r * r) + (gamma - gc) * r;
  return -(l - s.free_length_m) * r;
}

// A one-joint finger: the default index finger reduced to its proximal phalanx.
model::Hand one_joint_hand() {
  model::Hand h = model::default_hand();
  h.fingers[1].phalanges.resize(1);
  return h;
}

// Contact forces from the model's statics for the finger as sized.
model::FingerStatics statics_at(const model::Hand& h, int fi, const std::vector<double>& theta,
                                double tension) {
  const model::FingerChain chain = model::make_finger_chain(h, fi);
  std::vector<double> q(static_cast<size_t>(chain.dofs()), 0.0);
  for (size_t j = 0; j < theta.size(); ++j) q[2 + j] = theta[j];
  const auto pose = model::finger_pose(chain, q.data());
  return model::finger_statics(h.fingers[static_cast<size_t>(fi)], chain, q.data(), pose, tension);
}

// Free closing (no contact): joint j's equilibrium under tension T solves
// T·r_j + τ_dorsal,j(θ) = 0 on [θ_min, θ_max]; the net torque falls with θ (the spring stretches),
// so bisection. Returns the normalised flexion of the joint, 0…1.
double free_flexion(const model::Phalanx& p, double tension) {
  auto net = [&](double th) {
    return tension * p.tendon_moment_arm_m + model::dorsal_spring_torque(p.dorsal, th);
  };
  if (net(p.joint_min_rad) <= 0) return 0.0;
  if (net(p.joint_max_rad) >= 0) return 1.0;
  double lo = p.joint_min_rad, hi = p.joint_max_rad;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (net(mid) > 0 ? lo : hi) = mid;
  }
  return (0.5 * (lo + hi) - p.joint_min_rad) / (p.joint_max_rad - p.joint_min_rad);
}

// ---- The premise of the formulation: Eq. 3 torque is linear in the rate ----

TEST(SizingModel, DorsalTorqueIsLinearInRate) {
  model::DorsalSpring s = model::default_hand().fingers[0].phalanges[0].dorsal;
  for (double th : {0.0, 0.2, 0.5, 1.0, 2.0}) {
    s.rate_n_per_m = 1.0;
    const double u = model::dorsal_spring_torque(s, th);
    s.rate_n_per_m = 137.0;
    EXPECT_NEAR(model::dorsal_spring_torque(s, th), 137.0 * u, 1e-15);
    if (th > 0.5) {
      EXPECT_NEAR(u, u_wrapped(s, th), 1e-15);
    }
  }
}

// ---- Closed forms ----

// One joint, no tie-break: the objective R·T does not depend on k, the force constraint wants k
// small, so k sits on its lower bound; T is the least tension meeting the fingertip force (or the
// full closing); R sits on the excursion bound E/travel. Multipliers (Ipopt: ∇f + λᵀ∇g − z_L = 0)
// follow from stationarity in T, R and k.
TEST(SizingKkt, OneJointClosedForm) {
  const model::Hand h = one_joint_hand();
  SizingOptions opt;
  opt.rate_regularization = 0;
  opt.fingers = {"index"};
  opt.radius_min_m = 1e-3;  // below E/travel = 3.9 mm: the excursion bound, not the box, binds
  const model::Phalanx& p = h.fingers[1].phalanges[0];
  const model::Servo& servo = h.servos[static_cast<size_t>(h.servo_index(h.fingers[1].servo))];
  const double F = opt.fingertip_force_target_n;
  const double r = p.tendon_moment_arm_m;
  const double lever = p.contact_at * p.length_m;  // J_c for one joint: distance along the phalanx
  const double theta_g = 0.5 * p.joint_max_rad;
  const double k = p.dorsal.rate_n_per_m / opt.rate_factor;
  const double a_t = r / lever, a_k = u_wrapped(p.dorsal, theta_g) / lever;
  const double t_force = (F - a_k * k) / a_t;
  const double t_close = -k * u_wrapped(p.dorsal, p.joint_max_rad) / r;
  const double T = std::max(t_force, t_close);
  const double E = r * (p.joint_max_rad - p.joint_min_rad);
  const double R = E / servo.travel_rad;
  ASSERT_GT(t_force, t_close);  // the force constraint is the active one

  const SizingResult res = size_springs_and_tendons(h, opt);
  ASSERT_TRUE(res.converged) << res.status;
  const FingerSizing& f = res.fingers.at(0);
  EXPECT_NEAR(f.dorsal_rate_n_per_m[0], k, 1e-6 * k);
  EXPECT_NEAR(f.tendon_tension_n, T, 1e-6 * T);
  EXPECT_NEAR(f.pulley_radius_m, R, 1e-6 * R);
  EXPECT_NEAR(f.servo_torque_nm, R * T, 1e-6 * R * T);
  EXPECT_TRUE(has(f.active, "fingertip_force"));
  EXPECT_TRUE(has(f.active, "excursion"));
  EXPECT_TRUE(has(f.active, "rate_min[1]"));
  EXPECT_FALSE(has(f.active, "servo_stall"));

  // Multipliers, from the program itself.
  const FingerSizingProblem prob(h, 1, opt);
  const model::JetNlpResult nlp = solve_finger_problem(prob, opt);
  ASSERT_TRUE(nlp.success);
  const double stall = servo.stall_torque_nm;
  const double k_ref = p.dorsal.rate_n_per_m;
  for (int i = 0; i < prob.num_constraints(); ++i) {
    const std::string& name = prob.constraints()[i].name;
    if (name == "fingertip_force") {
      EXPECT_NEAR(nlp.lambda[i], -R * F / (stall * a_t), 1e-5 * R * F / (stall * a_t));
    } else if (name == "excursion") {
      EXPECT_NEAR(nlp.lambda[i], -T * E / (stall * servo.travel_rad),
                  1e-5 * T * E / (stall * servo.travel_rad));
    } else {
      EXPECT_NEAR(nlp.lambda[i], 0, 1e-7) << name;  // inactive
    }
  }
  const double zk = (-R * F / (stall * a_t)) * a_k * k_ref / F;  // > 0: a_k < 0
  EXPECT_GT(zk, 0);
  EXPECT_NEAR(nlp.z_lower[0], zk, 1e-5 * zk);
}

// Two joints (default index), no tie-break: k_1 on its lower bound, k_2 the least rate keeping
// T_2(s) ≥ (1 + m)·T_1(s) at every sample (or its own lower bound), T from the distal force
// f_2 = τ_2 / J_22 (J_c lower triangular), R on the excursion bound.
TEST(SizingKkt, TwoJointClosedForm) {
  const model::Hand h = model::default_hand();
  SizingOptions opt;
  opt.rate_regularization = 0;
  opt.fingers = {"index"};
  const auto& ph = h.fingers[1].phalanges;
  const model::Servo& servo = h.servos[static_cast<size_t>(h.servo_index(h.fingers[1].servo))];
  const double k1 = ph[0].dorsal.rate_n_per_m / opt.rate_factor;
  double k2 = ph[1].dorsal.rate_n_per_m / opt.rate_factor;
  for (int b = 0; b < opt.closing_samples; ++b) {
    const double s = double(b) / (opt.closing_samples - 1);
    model::DorsalSpring d1 = ph[0].dorsal, d2 = ph[1].dorsal;
    d1.rate_n_per_m = d2.rate_n_per_m = 1;
    const double c1 =
        -model::dorsal_spring_torque(d1, s * ph[0].joint_max_rad) / ph[0].tendon_moment_arm_m;
    const double c2 =
        -model::dorsal_spring_torque(d2, s * ph[1].joint_max_rad) / ph[1].tendon_moment_arm_m;
    if (c2 > 0) k2 = std::max(k2, (1 + opt.closing_margin) * c1 / c2 * k1);
  }
  const double lever2 = ph[1].contact_at * ph[1].length_m;
  const double theta2 = 0.5 * ph[1].joint_max_rad;
  const double u2 = u_wrapped(ph[1].dorsal, theta2);
  const double T = (opt.fingertip_force_target_n * lever2 - k2 * u2) / ph[1].tendon_moment_arm_m;
  const double E = ph[0].tendon_moment_arm_m * ph[0].joint_max_rad +
                   ph[1].tendon_moment_arm_m * ph[1].joint_max_rad;
  const double R = E / servo.travel_rad;

  const SizingResult res = size_springs_and_tendons(h, opt);
  ASSERT_TRUE(res.converged) << res.status;
  const FingerSizing& f = res.fingers.at(0);
  EXPECT_NEAR(f.dorsal_rate_n_per_m[0], k1, 1e-6 * k1);
  EXPECT_NEAR(f.dorsal_rate_n_per_m[1], k2, 1e-6 * k2);
  EXPECT_NEAR(f.tendon_tension_n, T, 1e-6 * T);
  EXPECT_NEAR(f.pulley_radius_m, R, 1e-6 * R);
}

// ---- KKT at the default hand's solution, checked with central differences (not the Jets) ----

TEST(SizingKkt, StationarityAndComplementarityByCentralDifferences) {
  const model::Hand h = model::default_hand();
  const SizingOptions opt;  // with the tie-break
  for (int fi = 0; fi < static_cast<int>(h.fingers.size()); ++fi) {
    const FingerSizingProblem prob(h, fi, opt);
    const model::JetNlpResult r = solve_finger_problem(prob, opt);
    ASSERT_TRUE(r.success) << r.status;
    const int n = prob.num_variables(), m = prob.num_constraints();
    std::vector<double> grad(n), jac(static_cast<size_t>(m * n)), g(m), gp(m), gm(m);
    for (int i = 0; i < n; ++i) {
      std::vector<double> xp = r.x, xm = r.x;
      const double hstep = 1e-6 * std::max(1.0, std::abs(r.x[i]));
      xp[i] += hstep;
      xm[i] -= hstep;
      double fp, fm;
      prob.evaluate(xp.data(), &fp, gp.data());
      prob.evaluate(xm.data(), &fm, gm.data());
      grad[i] = (fp - fm) / (2 * hstep);
      for (int c = 0; c < m; ++c) jac[c * n + i] = (gp[c] - gm[c]) / (2 * hstep);
    }
    double f;
    prob.evaluate(r.x.data(), &f, g.data());
    double scale = 0;
    for (int i = 0; i < n; ++i) scale = std::max(scale, std::abs(grad[i]));
    for (int i = 0; i < n; ++i) {
      double res = grad[i] - r.z_lower[i] + r.z_upper[i];
      for (int c = 0; c < m; ++c) res += r.lambda[c] * jac[c * n + i];
      EXPECT_NEAR(res, 0, 1e-5 * std::max(scale, 1e-3)) << h.fingers[fi].name << " x" << i;
      // Complementarity on the bounds.
      EXPECT_NEAR(r.z_lower[i] * (r.x[i] - prob.x_lower()[i]), 0, 1e-7);
    }
    for (int c = 0; c < m; ++c) {
      const auto& con = prob.constraints()[c];
      double slack = std::isfinite(con.lower) ? g[c] - con.lower : con.upper - g[c];
      EXPECT_GE(slack, -1e-8) << con.name;
      EXPECT_NEAR(r.lambda[c] * slack, 0, 1e-7) << con.name;
      // Sign: lower-bounded rows have λ ≤ 0, upper-bounded λ ≥ 0 (Ipopt: L = f + λᵀg).
      if (std::isfinite(con.lower)) {
        EXPECT_LE(r.lambda[c], 1e-9) << con.name;
      }
      if (std::isfinite(con.upper)) {
        EXPECT_GE(r.lambda[c], -1e-9) << con.name;
      }
    }
  }
}

// ---- Jet derivatives against central differences ----

TEST(SizingGradients, JetsAgreeWithCentralDifferences) {
  const model::Hand h = model::default_hand();
  SizingOptions opt;
  opt.require_no_ejection = true;  // every row kind present
  for (int fi : {0, 1}) {
    const FingerSizingProblem prob(h, fi, opt);
    const int n = prob.num_variables(), m = prob.num_constraints();
    // A point away from the bounds and the start.
    std::vector<double> x(n);
    for (int i = 0; i < n; ++i) x[i] = 0.7 + 0.13 * i;
    using J = ceres::Jet<double, 6>;
    std::vector<J> xj(n), gj(m);
    for (int i = 0; i < n; ++i) xj[i] = J(x[i], i);
    J fj;
    prob.evaluate(xj.data(), &fj, gj.data());
    std::vector<double> gp(m), gm(m);
    for (int i = 0; i < n; ++i) {
      std::vector<double> xp = x, xm = x;
      const double hs = 1e-6;
      xp[i] += hs;
      xm[i] -= hs;
      double fp, fm;
      prob.evaluate(xp.data(), &fp, gp.data());
      prob.evaluate(xm.data(), &fm, gm.data());
      EXPECT_NEAR(fj.v[i], (fp - fm) / (2 * hs), 1e-7 * std::max(1.0, std::abs(fj.v[i])));
      for (int c = 0; c < m; ++c)
        EXPECT_NEAR(gj[c].v[i], (gp[c] - gm[c]) / (2 * hs),
                    1e-7 * std::max(1.0, std::abs(gj[c].v[i])))
            << prob.constraints()[c].name;
    }
  }
}

// ---- Constraints recomputed with the double model at the sized default hand ----

TEST(SizingSolution, ConstraintsHoldInTheModel) {
  const model::Hand h = model::default_hand();
  const SizingOptions opt;
  const SizingResult res = size_springs_and_tendons(h, opt);
  ASSERT_TRUE(res.converged) << res.status;
  ASSERT_EQ(res.fingers.size(), h.fingers.size());
  for (size_t fi = 0; fi < h.fingers.size(); ++fi) {
    const FingerSizing& f = res.fingers[fi];
    const model::Finger& sized = res.sized_hand.fingers[fi];
    const model::Servo& servo = h.servos[static_cast<size_t>(h.servo_index(sized.servo))];
    const size_t n = sized.phalanges.size();
    std::vector<double> theta;
    double E = 0;
    for (const auto& p : sized.phalanges) {
      theta.push_back(p.joint_min_rad + 0.5 * (p.joint_max_rad - p.joint_min_rad));
      E += p.tendon_moment_arm_m * (p.joint_max_rad - p.joint_min_rad);
    }
    const double T = f.tendon_tension_n;
    // Fingertip force from the statics (J_cᵀ f = τ).
    const model::FingerStatics st = statics_at(res.sized_hand, static_cast<int>(fi), theta, T);
    ASSERT_TRUE(st.solvable);
    EXPECT_GE(st.contact_force[n - 1], opt.fingertip_force_target_n * (1 - 1e-8)) << f.finger;
    EXPECT_NEAR(f.fingertip_force_n, st.contact_force[n - 1], 1e-9);
    // Servo and tendon.
    EXPECT_LE(sized.tendon_pulley_radius_m * T, servo.stall_torque_nm * (1 + 1e-9));
    EXPECT_LE(T, h.control.max_tendon_tension_n * (1 + 1e-9));
    EXPECT_GE(sized.tendon_pulley_radius_m * servo.travel_rad, E * (1 - 1e-8));
    EXPECT_NEAR(f.servo_torque_nm, sized.tendon_pulley_radius_m * T, 1e-15);
    // Full closing and proximal-first at the samples, from the spring model.
    for (size_t j = 0; j < n; ++j) {
      const auto& p = sized.phalanges[j];
      EXPECT_GE(T * p.tendon_moment_arm_m + model::dorsal_spring_torque(p.dorsal, p.joint_max_rad),
                -1e-12);
    }
    for (size_t j = 0; j + 1 < n; ++j)
      for (int b = 0; b < opt.closing_samples; ++b) {
        const double s = double(b) / (opt.closing_samples - 1);
        auto tj = [&](const model::Phalanx& p) {
          return -model::dorsal_spring_torque(
                     p.dorsal, p.joint_min_rad + s * (p.joint_max_rad - p.joint_min_rad)) /
                 p.tendon_moment_arm_m;
        };
        EXPECT_GE(tj(sized.phalanges[j + 1]),
                  (1 + opt.closing_margin) * tj(sized.phalanges[j]) * (1 - 1e-8))
            << f.finger << " pair " << j << " s=" << s;
      }
    // Rates and radius within the default bounds (current ÷/× factor).
    for (size_t j = 0; j < n; ++j) {
      const double k0 = h.fingers[fi].phalanges[j].dorsal.rate_n_per_m;
      EXPECT_GE(f.dorsal_rate_n_per_m[j], k0 / opt.rate_factor * (1 - 1e-9));
      EXPECT_LE(f.dorsal_rate_n_per_m[j], k0 * opt.rate_factor * (1 + 1e-9));
    }
    // Sizing never needs more servo torque than the hand as given (when that one was feasible).
    if (f.before_violated.empty()) {
      EXPECT_LE(f.servo_torque_nm, f.servo_torque_before_nm * (1 + 1e-9));
    }
  }
}

// ---- Proximal-first in a simulated free closing of the sized hand ----

TEST(SizingSolution, SizedHandClosesProximalFirst) {
  const model::Hand h = model::default_hand();
  const SizingResult res = size_springs_and_tendons(h, {});
  ASSERT_TRUE(res.converged) << res.status;
  for (size_t fi = 0; fi < h.fingers.size(); ++fi) {
    const model::Finger& f = res.sized_hand.fingers[fi];
    const double t_op = res.fingers[fi].tendon_tension_n;
    int first = -1;
    for (int step = 1; step <= 20000; ++step) {
      const double T = t_op * step / 20000.0;
      std::vector<double> frac;
      for (const auto& p : f.phalanges) frac.push_back(free_flexion(p, T));
      if (first < 0)
        for (size_t j = 0; j < frac.size(); ++j)
          if (frac[j] > 0) {
            first = static_cast<int>(j);
            break;
          }
      // Through the motion the proximal joint stays ahead in normalised flexion.
      for (size_t j = 0; j + 1 < frac.size(); ++j)
        ASSERT_GE(frac[j], frac[j + 1] - 1e-9) << f.name << " T=" << T;
      if (step == 20000) {
        for (double v : frac) {
          EXPECT_EQ(v, 1.0) << f.name << ": closes fully at the operating tension";
        }
      }
    }
    EXPECT_EQ(first, 0) << f.name << ": the proximal joint moves first";
    // Threshold tensions increase distally with the margin.
    const auto& thr = res.fingers[fi].threshold_tension_n;
    for (size_t j = 0; j + 1 < thr.size(); ++j) EXPECT_GE(thr[j + 1], 1.1 * thr[j] * (1 - 1e-8));
  }
}

// ---- Infeasibility is reported, not thrown ----

TEST(SizingInfeasible, WeakServoIsReportedWithItsBlocker) {
  model::Hand h = model::default_hand();
  for (auto& s : h.servos) s.stall_torque_nm = 0.03;
  SizingOptions opt;
  opt.fingers = {"index"};
  const SizingResult res = size_springs_and_tendons(h, opt);
  EXPECT_FALSE(res.converged);
  ASSERT_EQ(res.fingers.size(), 1u);
  const FingerSizing& f = res.fingers[0];
  EXPECT_FALSE(f.converged);
  EXPECT_EQ(f.status.rfind("Infeasible", 0), 0u) << f.status;
  EXPECT_TRUE(has(f.blocking, "servo_stall")) << f.status;
  EXPECT_NE(res.status.find("index"), std::string::npos);
  // The unsized finger is left as it was.
  EXPECT_EQ(res.sized_hand.fingers[1].tendon_pulley_radius_m, h.fingers[1].tendon_pulley_radius_m);
}

TEST(SizingInfeasible, ForceBeyondTheTendonIsReported) {
  const model::Hand h = model::default_hand();
  SizingOptions opt;
  opt.fingers = {"middle"};
  opt.fingertip_force_target_n = 15.0;  // needs ~90 N of tendon tension: both limits block
  const SizingResult res = size_springs_and_tendons(h, opt);
  EXPECT_FALSE(res.converged);
  EXPECT_EQ(res.fingers.at(0).status.rfind("Infeasible", 0), 0u);
  EXPECT_FALSE(res.fingers.at(0).blocking.empty());
  // The largest reachable force, checked by sizing for just below and above it.
  const double fmax = res.fingers.at(0).fingertip_force_max_n;
  ASSERT_GT(fmax, 0);
  EXPECT_LT(fmax, opt.fingertip_force_target_n);
  opt.fingertip_force_target_n = fmax * 0.999;
  EXPECT_TRUE(size_springs_and_tendons(h, opt).converged);
  opt.fingertip_force_target_n = fmax * 1.01;
  EXPECT_FALSE(size_springs_and_tendons(h, opt).converged);
  std::printf("15 N target: %s\n", res.fingers.at(0).status.c_str());
}

TEST(SizingInfeasible, TargetAboveTheFirmwareLimit) {
  const model::Hand h = model::default_hand();
  SizingOptions opt;
  opt.fingertip_force_target_n = h.control.max_fingertip_force_n * 2;
  const SizingResult res = size_springs_and_tendons(h, opt);
  EXPECT_FALSE(res.converged);
  for (const auto& f : res.fingers) EXPECT_TRUE(has(f.blocking, "control.max_fingertip_force_n"));
}

TEST(SizingOptionsCheck, MalformedOptionsThrow) {
  const model::Hand h = model::default_hand();
  SizingOptions opt;
  opt.fingertip_force_target_n = 0;
  EXPECT_THROW(size_springs_and_tendons(h, opt), std::invalid_argument);
  opt = {};
  opt.fingers = {"sixth"};
  EXPECT_THROW(size_springs_and_tendons(h, opt), std::invalid_argument);
  opt = {};
  opt.grasp_angles_rad["index"] = {0.5};
  EXPECT_THROW(size_springs_and_tendons(h, opt), std::invalid_argument);
}

// ---- No-ejection option: every phalanx keeps pushing at the reference grasp ----

// With no ejection required the index cannot reach the 2 N target within the bounds
// (optimize/sizing/README.md): the result says so, names its blockers, and the largest force it
// reports is the threshold — sized for just below it every contact pushes (recomputed with the
// statics), just above it the finger is still infeasible.
TEST(SizingSolution, NoEjectionKeepsEveryContact) {
  const model::Hand h = model::default_hand();
  SizingOptions opt;
  opt.require_no_ejection = true;
  opt.fingers = {"index"};
  const SizingResult res = size_springs_and_tendons(h, opt);
  const FingerSizing& f = res.fingers.at(0);
  EXPECT_FALSE(res.converged);
  EXPECT_FALSE(f.blocking.empty()) << f.status;
  const double fmax = f.fingertip_force_max_n;
  ASSERT_GT(fmax, 0);
  ASSERT_LT(fmax, opt.fingertip_force_target_n);
  opt.fingertip_force_target_n = fmax * 0.999;
  const SizingResult below = size_springs_and_tendons(h, opt);
  ASSERT_TRUE(below.converged) << below.status;
  const FingerSizing& g = below.fingers.at(0);
  std::vector<double> theta;
  for (const auto& p : h.fingers[1].phalanges)
    theta.push_back(p.joint_min_rad +
                    opt.grasp_flexion_fraction * (p.joint_max_rad - p.joint_min_rad));
  const model::FingerStatics st = statics_at(below.sized_hand, 1, theta, g.tendon_tension_n);
  for (size_t k = 0; k < theta.size(); ++k)
    EXPECT_GE(st.contact_force[k], -1e-9) << "phalanx " << k;
  EXPECT_GE(st.contact_force[theta.size() - 1], opt.fingertip_force_target_n * (1 - 1e-8));
  opt.fingertip_force_target_n = fmax * 1.01;
  EXPECT_FALSE(size_springs_and_tendons(h, opt).converged);
}

// ---- Determinism and the sized hand as input to every command ----

TEST(SizingSolution, Deterministic) {
  const model::Hand h = model::default_hand();
  const SizingResult a = size_springs_and_tendons(h, {});
  const SizingResult b = size_springs_and_tendons(h, {});
  EXPECT_EQ(model::hand_to_yaml(a.sized_hand), model::hand_to_yaml(b.sized_hand));
  for (size_t i = 0; i < a.fingers.size(); ++i) {
    EXPECT_EQ(a.fingers[i].tendon_tension_n, b.fingers[i].tendon_tension_n);
    EXPECT_EQ(a.fingers[i].iterations, b.fingers[i].iterations);
  }
}

TEST(SizingSolution, SizedHandIsValidInput) {
  const model::Hand h = model::default_hand();
  const SizingResult res = size_springs_and_tendons(h, {});
  ASSERT_TRUE(res.converged);
  EXPECT_NO_THROW(model::validate_hand(res.sized_hand, "<sized>"));
  const std::string path = "/tmp/foldhand_sizing_" + std::to_string(::getpid()) + ".yaml";
  {
    std::ofstream out(path);
    out << model::hand_to_yaml(res.sized_hand);
  }
  const model::Hand back = model::load_hand_file(path);
  std::remove(path.c_str());
  EXPECT_EQ(model::hand_to_yaml(back), model::hand_to_yaml(res.sized_hand));
  for (size_t fi = 0; fi < h.fingers.size(); ++fi) {
    EXPECT_NEAR(back.fingers[fi].tendon_pulley_radius_m, res.fingers[fi].pulley_radius_m, 1e-12);
    for (size_t j = 0; j < back.fingers[fi].phalanges.size(); ++j)
      EXPECT_NEAR(back.fingers[fi].phalanges[j].dorsal.rate_n_per_m,
                  res.fingers[fi].dorsal_rate_n_per_m[j], 1e-9);
  }
}

// The default hand's sizing rebuilt here from the model's own functions (finger statics and
// Eq. 3), not from the program's tables: R on the larger of the excursion bound and its box bound,
// T the least tension that meets the fingertip force and full closing at the sized rates, the
// proximal rate on its lower bound and each distal one the least the 10 % ordering allows, the
// "before" tension the same least tension at the hand's own rates, and the hand as given breaking
// exactly the requirements computed here (optimize/sizing/README.md states each of these;
// bench_sizing prints the figures of its table).
TEST(SizingSolution, DefaultHandSizingIsRebuiltFromTheModel) {
  const model::Hand h = model::default_hand();
  const SizingOptions opt;
  const SizingResult res = size_springs_and_tendons(h, opt);
  ASSERT_TRUE(res.converged) << res.status;
  ASSERT_EQ(res.fingers.size(), h.fingers.size());
  const double rel = 1e-6;
  for (size_t fi = 0; fi < h.fingers.size(); ++fi) {
    const model::Finger& given = h.fingers[fi];
    const model::Finger& sized = res.sized_hand.fingers[fi];
    const FingerSizing& f = res.fingers[fi];
    const model::Servo& servo = h.servos[static_cast<size_t>(h.servo_index(given.servo))];
    const size_t n = given.phalanges.size();
    std::vector<double> theta;
    double E = 0;
    for (const auto& p : given.phalanges) {
      theta.push_back(p.joint_min_rad +
                      opt.grasp_flexion_fraction * (p.joint_max_rad - p.joint_min_rad));
      E += p.tendon_moment_arm_m * (p.joint_max_rad - p.joint_min_rad);
    }
    // Least tension for a finger's rates: the distal force is affine in T (two statics solves
    // give the line), and full closing needs T·r_j ≥ −τ_dorsal,j(θ_max).
    auto least_tension = [&](const model::Hand& hh) {
      const double f1 = statics_at(hh, static_cast<int>(fi), theta, 1.0).contact_force[n - 1];
      const double f2 = statics_at(hh, static_cast<int>(fi), theta, 2.0).contact_force[n - 1];
      double T = 1.0 + (opt.fingertip_force_target_n - f1) / (f2 - f1);
      for (const auto& p : hh.fingers[fi].phalanges)
        T = std::max(
            T, -model::dorsal_spring_torque(p.dorsal, p.joint_max_rad) / p.tendon_moment_arm_m);
      return T;
    };
    // Radius: the least servo torque wants R small, the excursion bound and the box hold it up.
    const double R =
        std::max(E / servo.travel_rad, given.tendon_pulley_radius_m / opt.radius_factor);
    EXPECT_NEAR(f.pulley_radius_m, R, rel * R) << f.finger;
    EXPECT_EQ(sized.tendon_pulley_radius_m, f.pulley_radius_m);
    const double T = least_tension(res.sized_hand);
    EXPECT_NEAR(f.tendon_tension_n, T, rel * T) << f.finger;
    EXPECT_NEAR(f.servo_torque_nm, R * T, rel * R * T) << f.finger;
    // Rates: proximal on its lower bound; each distal one the least keeping T_{j+1}(s) ≥
    // (1 + m)·T_j(s) at the samples, T_j(s) = −k_j·u_j(θ_j(s))/r_j (u per unit rate).
    ASSERT_EQ(f.dorsal_rate_n_per_m.size(), n);
    EXPECT_NEAR(f.dorsal_rate_n_per_m[0], given.phalanges[0].dorsal.rate_n_per_m / opt.rate_factor,
                rel * f.dorsal_rate_n_per_m[0])
        << f.finger;
    auto per_rate = [&](const model::Phalanx& p, double s) {
      model::DorsalSpring d = p.dorsal;
      d.rate_n_per_m = 1;
      return -model::dorsal_spring_torque(
                 d, p.joint_min_rad + s * (p.joint_max_rad - p.joint_min_rad)) /
             p.tendon_moment_arm_m;
    };
    for (size_t j = 0; j + 1 < n; ++j) {
      double k_next = given.phalanges[j + 1].dorsal.rate_n_per_m / opt.rate_factor;
      for (int b = 0; b < opt.closing_samples; ++b) {
        const double s = double(b) / (opt.closing_samples - 1);
        const double c = per_rate(given.phalanges[j], s),
                     c_next = per_rate(given.phalanges[j + 1], s);
        if (c_next > 0)
          k_next =
              std::max(k_next, (1 + opt.closing_margin) * c / c_next * f.dorsal_rate_n_per_m[j]);
      }
      EXPECT_NEAR(f.dorsal_rate_n_per_m[j + 1], k_next, rel * k_next)
          << f.finger << " joint " << j + 2;
    }
    // The reference grasp's contact forces are the statics' at T; the phalanx before the distal
    // one is pulled off the object (ejection, FingerStatics.StraightFingerEjectsItsProximalPhalanx;
    // the thumb's proximal phalanx presses, its middle one does not).
    const model::FingerStatics st = statics_at(res.sized_hand, static_cast<int>(fi), theta, T);
    for (size_t k = 0; k < n; ++k)
      EXPECT_NEAR(f.contact_force_n[k], st.contact_force[k], 1e-6) << f.finger << " phalanx " << k;
    EXPECT_LT(f.contact_force_n[n - 2], 0.0) << f.finger;

    // Before: the hand's own rates and radius at its least tension, and what that breaks.
    const double T0 = least_tension(h);
    EXPECT_NEAR(f.tendon_tension_before_n, T0, rel * T0) << f.finger;
    EXPECT_NEAR(f.servo_torque_before_nm, given.tendon_pulley_radius_m * T0, rel * T0) << f.finger;
    bool order_broken = false;
    for (size_t j = 0; j + 1 < n; ++j)
      for (int b = 0; b < opt.closing_samples; ++b) {
        const double s = double(b) / (opt.closing_samples - 1);
        const auto& p = given.phalanges[j];
        const auto& q = given.phalanges[j + 1];
        const double t = per_rate(p, s) * p.dorsal.rate_n_per_m;
        const double t_next = per_rate(q, s) * q.dorsal.rate_n_per_m;
        if (t > 0 && t_next < (1 + opt.closing_margin) * t * (1 - 1e-6)) order_broken = true;
      }
    const bool excursion_short = given.tendon_pulley_radius_m * servo.travel_rad < E * (1 - 1e-6);
    bool said_order = false, said_excursion = false, said_other = false;
    for (const auto& v : f.before_violated) {
      if (v.rfind("proximal_first", 0) == 0)
        said_order = true;
      else if (v == "excursion")
        said_excursion = true;
      else
        said_other = true;
    }
    EXPECT_EQ(said_order, order_broken) << f.finger;
    EXPECT_EQ(said_excursion, excursion_short) << f.finger;
    EXPECT_FALSE(said_other) << f.finger;  // force and closing hold at the least tension
  }
  // The README's two diagnoses of the hand as given: equal springs break the ordering, and the
  // thumb's 8 mm pulley cannot take up its tendon in the servo's travel.
  EXPECT_FALSE(res.fingers[1].before_violated.empty());
  bool thumb_excursion = false;
  for (const auto& v : res.fingers[0].before_violated) thumb_excursion |= v == "excursion";
  EXPECT_TRUE(thumb_excursion);
}

}  // namespace
