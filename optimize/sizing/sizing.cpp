#include "optimize/sizing/sizing.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "model/io/text_format.hpp"
#include "model/kinematics/finger_chain.hpp"
#include "model/kinematics/forward_kinematics.hpp"
#include "model/solvers/jet_nlp.hpp"
#include "model/statics/dorsal_spring.hpp"
#include "model/statics/finger_statics.hpp"

namespace foldhand::optimize::sizing {
using io::fmt;
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kActiveTol = 1e-6;  // on scaled (O(1)) constraint values and variables

// Torque of the dorsal spring per unit rate, u(θ) = τ_dorsal(θ)/k (Eq. 3 tension is k·stretch, so
// the torque is exactly linear in k). The model's own double function with k = 1: no copy of Eq. 3.
double torque_per_rate(const model::DorsalSpring& s, double theta) {
  model::DorsalSpring unit = s;
  unit.rate_n_per_m = 1.0;
  return model::dorsal_spring_torque(unit, theta);
}

std::vector<double> grasp_angles(const model::Finger& f, const SizingOptions& opt) {
  const auto it = opt.grasp_angles_rad.find(f.name);
  std::vector<double> q;
  if (it != opt.grasp_angles_rad.end()) {
    if (it->second.size() != f.phalanges.size())
      throw std::invalid_argument("sizing: grasp_angles_rad[" + f.name + "] needs " +
                                  std::to_string(f.phalanges.size()) + " angles");
    q = it->second;
  } else {
    for (const auto& p : f.phalanges)
      q.push_back(p.joint_min_rad +
                  opt.grasp_flexion_fraction * (p.joint_max_rad - p.joint_min_rad));
  }
  return q;
}

// Contact forces of the enveloping grasp at angles θ for tension T and the finger's own rates: the
// model's statics (J_cᵀ f = τ), double-valued.
model::FingerStatics grasp_statics(const model::Hand& hand, int fi, const model::Finger& finger,
                                   const std::vector<double>& theta, double tension) {
  const model::FingerChain chain = model::make_finger_chain(hand, fi);
  std::vector<double> q(static_cast<size_t>(chain.dofs()), 0.0);
  for (size_t j = 0; j < theta.size(); ++j) q[2 + j] = theta[j];
  const model::FingerPose<double> pose = model::finger_pose(chain, q.data());
  return model::finger_statics(finger, chain, q.data(), pose, tension);
}

}  // namespace

const char* group_name(Group g) {
  switch (g) {
    case Group::kFingertipForce:
      return "fingertip_force";
    case Group::kNoEjection:
      return "no_ejection";
    case Group::kProximalFirst:
      return "proximal_first";
    case Group::kFullClosing:
      return "full_closing";
    case Group::kServoStall:
      return "servo_stall";
    case Group::kTensionMax:
      return "tension_max";
    case Group::kExcursion:
      return "excursion";
  }
  return "?";
}

void FingerSizingProblem::add_row(Row r, Group g, std::string name, double lower, double upper) {
  rows_.push_back(r);
  constraints_.push_back({g, std::move(name), lower, upper});
}

FingerSizingProblem::FingerSizingProblem(const model::Hand& hand, int fi,
                                         const SizingOptions& opt) {
  const model::Finger& f = hand.fingers.at(static_cast<size_t>(fi));
  n_ = static_cast<int>(f.phalanges.size());
  if (n_ < 1 || n_ > model::kMaxPhalanges)
    throw std::invalid_argument("sizing: finger " + f.name + " has an unsupported joint count");
  const int si = hand.servo_index(f.servo);
  if (si < 0) throw std::invalid_argument("sizing: finger " + f.name + " has no servo");
  const model::Servo& servo = hand.servos[static_cast<size_t>(si)];
  if (!(servo.stall_torque_nm > 0) || !(servo.travel_rad > 0))
    throw std::invalid_argument("sizing: servo " + servo.name + " needs stall torque and travel");

  Tables& t = tab_;
  t.stall = servo.stall_torque_nm;
  t.travel = servo.travel_rad;
  t.tension_max = hand.control.max_tendon_tension_n;
  t.target = opt.fingertip_force_target_n;
  t.margin = opt.closing_margin;
  const int ns = std::max(1, opt.closing_samples);
  for (int b = 0; b < ns; ++b) t.samples.push_back(ns == 1 ? 0.0 : double(b) / (ns - 1));
  t.u_closing.assign(t.samples.size(), std::vector<double>(static_cast<size_t>(n_)));
  for (int j = 0; j < n_; ++j) {
    const model::Phalanx& p = f.phalanges[static_cast<size_t>(j)];
    t.moment_arm.push_back(p.tendon_moment_arm_m);
    t.u_max.push_back(torque_per_rate(p.dorsal, p.joint_max_rad));
    for (size_t b = 0; b < t.samples.size(); ++b)
      t.u_closing[b][j] = torque_per_rate(
          p.dorsal, p.joint_min_rad + t.samples[b] * (p.joint_max_rad - p.joint_min_rad));
    t.excursion += p.tendon_moment_arm_m * (p.joint_max_rad - p.joint_min_rad);
  }

  // Statics at the reference grasp are linear in (T, k): f = a_T·T + Σ_j a_j·k_j. The coefficients
  // come from the model's own finger_statics with unit inputs (T = 1, no springs; then k_j = 1).
  t.grasp = grasp_angles(f, opt);
  {
    model::Finger probe = f;
    for (auto& p : probe.phalanges) p.dorsal.rate_n_per_m = 0;
    const model::FingerStatics st = grasp_statics(hand, fi, probe, t.grasp, 1.0);
    if (!st.solvable)
      throw std::invalid_argument("sizing: the reference grasp of " + f.name +
                                  " is singular (J_c not invertible)");
    t.force_per_tension.assign(st.contact_force.begin(), st.contact_force.begin() + n_);
    for (int j = 0; j < n_; ++j) {
      model::Finger pj = probe;
      pj.phalanges[static_cast<size_t>(j)].dorsal.rate_n_per_m = 1.0;
      const model::FingerStatics sj = grasp_statics(hand, fi, pj, t.grasp, 0.0);
      t.force_per_rate.emplace_back(sj.contact_force.begin(), sj.contact_force.begin() + n_);
    }
  }

  // Variables, scaled by the hand's current values so that Ipopt sees O(1) numbers.
  for (int j = 0; j < n_; ++j) {
    const double cur = f.phalanges[static_cast<size_t>(j)].dorsal.rate_n_per_m;
    const double lo = opt.rate_min_n_per_m.value_or(cur / opt.rate_factor);
    const double hi = opt.rate_max_n_per_m.value_or(cur * opt.rate_factor);
    if (!(lo > 0) || !(hi >= lo))
      throw std::invalid_argument("sizing: rate bounds of " + f.name + " must be 0 < min ≤ max");
    const double ref = cur > 0 ? cur : std::sqrt(lo * hi);
    k_cur_.push_back(ref);
    k_ref_.push_back(ref);
    x_lo_.push_back(lo / ref);
    x_hi_.push_back(hi / ref);
  }
  {
    const double cur = f.tendon_pulley_radius_m;
    const double lo = opt.radius_min_m.value_or(cur / opt.radius_factor);
    const double hi = opt.radius_max_m.value_or(cur * opt.radius_factor);
    if (!(lo > 0) || !(hi >= lo))
      throw std::invalid_argument("sizing: radius bounds of " + f.name + " must be 0 < min ≤ max");
    r_ref_ = cur > 0 ? cur : std::sqrt(lo * hi);
    x_lo_.push_back(lo / r_ref_);
    x_hi_.push_back(hi / r_ref_);
  }
  t_ref_ = t.tension_max > 0 ? t.tension_max : 10.0;
  x_lo_.push_back(0.0);
  x_hi_.push_back(kInf);
  regularization_ = opt.rate_regularization;

  // Constraints, each scaled by a reference of its own units.
  const int d = n_ - 1;
  add_row({Kind::kForce, d, 0, t.target}, Group::kFingertipForce, "fingertip_force", 1.0, kInf);
  if (opt.require_no_ejection)
    for (int k = 0; k < d; ++k)
      add_row({Kind::kForce, k, 0, t.target}, Group::kNoEjection,
              "no_ejection[" + std::to_string(k + 1) + "]", 0.0, kInf);
  for (int j = 0; j + 1 < n_; ++j)
    for (size_t b = 0; b < t.samples.size(); ++b) {
      const auto& u = t.u_closing[b];
      const double scale = std::max(-k_ref_[j + 1] * u[j + 1] / t.moment_arm[j + 1],
                                    -k_ref_[j] * u[j] / t.moment_arm[j]);
      if (!(scale > 0)) continue;  // both springs slack there: no ordering to impose
      add_row({Kind::kProximal, j, static_cast<int>(b), scale}, Group::kProximalFirst,
              "proximal_first[" + std::to_string(j + 1) + "<" + std::to_string(j + 2) +
                  "]@s=" + fmt("%.3g", t.samples[b]),
              0.0, kInf);
    }
  if (opt.require_full_closing)
    for (int j = 0; j < n_; ++j) {
      const double scale = -k_ref_[j] * t.u_max[j];
      if (!(scale > 0)) continue;  // a slack spring cannot stop the joint
      add_row({Kind::kClosing, j, 0, scale}, Group::kFullClosing,
              "full_closing[" + std::to_string(j + 1) + "]", 0.0, kInf);
    }
  add_row({Kind::kStall, 0, 0, t.stall}, Group::kServoStall, "servo_stall", -kInf, 1.0);
  if (t.tension_max > 0)
    add_row({Kind::kTension, 0, 0, t.tension_max}, Group::kTensionMax, "tension_max", -kInf, 1.0);
  if (t.excursion > 0)
    add_row({Kind::kExcursion, 0, 0, t.excursion}, Group::kExcursion, "excursion", 0.0, kInf);
}

std::vector<double> FingerSizingProblem::start() const {
  // The hand's design (x = 1) clamped into the bounds; the tension at half its reference.
  std::vector<double> x(static_cast<size_t>(n_ + 2), 1.0);
  x[n_ + 1] = 0.5;
  for (size_t i = 0; i < x.size(); ++i) x[i] = std::clamp(x[i], x_lo_[i], x_hi_[i]);
  return x;
}

void FingerSizingProblem::relax(Group g) {
  for (auto& c : constraints_)
    if (c.group == g) {
      c.lower = -kInf;
      c.upper = kInf;
    }
}

void FingerSizingProblem::relax_variable_bounds() {
  for (int i = 0; i <= n_; ++i) {
    x_lo_[i] *= 1e-3;
    x_hi_[i] *= 1e3;
  }
}

model::JetNlpResult solve_finger_problem(const FingerSizingProblem& p, const SizingOptions& opt) {
  constexpr int kJetSize = model::kMaxPhalanges + 2;
  model::JetNlpBounds b;
  b.x_lower = p.x_lower();
  b.x_upper = p.x_upper();
  for (const auto& c : p.constraints()) {
    b.g_lower.push_back(c.lower);
    b.g_upper.push_back(c.upper);
  }
  model::JetNlpOptions o;
  o.tolerance = opt.tolerance;
  o.max_iterations = opt.max_iterations;
  return model::solve_jet_nlp<kJetSize>(p, b, p.start(), o);
}

void FingerSizingProblem::maximize_fingertip_force() {
  maximize_force_ = true;
  relax(Group::kFingertipForce);
}

namespace {

using Problem = FingerSizingProblem;

model::JetNlpResult solve(const Problem& p, const SizingOptions& opt) {
  return solve_finger_problem(p, opt);
}

// Largest scaled violation of constraints and bounds at x (double-valued evaluation).
double max_violation(const Problem& p, const std::vector<double>& x) {
  std::vector<double> g(static_cast<size_t>(p.num_constraints()));
  double f;
  p.evaluate(x.data(), &f, g.data());
  double v = 0;
  for (size_t i = 0; i < g.size(); ++i) {
    v = std::max(v, p.constraints()[i].lower - g[i]);
    v = std::max(v, g[i] - p.constraints()[i].upper);
  }
  for (size_t i = 0; i < x.size(); ++i) {
    v = std::max(v, p.x_lower()[i] - x[i]);
    v = std::max(v, x[i] - p.x_upper()[i]);
  }
  return v;
}

// The least tension with which the finger as given meets the force (and closing, no-ejection)
// requirements: every one is linear in T.
double tension_needed(const Problem::Tables& t, const std::vector<double>& k,
                      const SizingOptions& o) {
  const int n = static_cast<int>(k.size());
  double need = 0;
  auto force_row = [&](int row, double bound) {
    double rest = 0;
    for (int j = 0; j < n; ++j) rest += t.force_per_rate[j][row] * k[j];
    if (t.force_per_tension[row] > 0)
      need = std::max(need, (bound - rest) / t.force_per_tension[row]);
  };
  force_row(n - 1, t.target);
  if (o.require_no_ejection)
    for (int r = 0; r + 1 < n; ++r) force_row(r, 0.0);
  if (o.require_full_closing)
    for (int j = 0; j < n; ++j) need = std::max(need, -k[j] * t.u_max[j] / t.moment_arm[j]);
  return need;
}

void fill_physics(FingerSizing& out, const model::Hand& hand, int fi, const model::Finger& sized,
                  const Problem::Tables& t) {
  const int n = static_cast<int>(sized.phalanges.size());
  out.threshold_tension_n.clear();
  out.closing_ratio_min.clear();
  for (int j = 0; j < n; ++j) {
    const auto& p = sized.phalanges[static_cast<size_t>(j)];
    out.threshold_tension_n.push_back(-model::dorsal_spring_torque(p.dorsal, p.joint_min_rad) /
                                      p.tendon_moment_arm_m);
  }
  for (int j = 0; j + 1 < n; ++j) {
    double ratio = kInf;
    for (size_t b = 0; b < t.samples.size(); ++b) {
      const auto& a = sized.phalanges[static_cast<size_t>(j)];
      const auto& c = sized.phalanges[static_cast<size_t>(j + 1)];
      const double s = t.samples[b];
      const double ta = -model::dorsal_spring_torque(
                            a.dorsal, a.joint_min_rad + s * (a.joint_max_rad - a.joint_min_rad)) /
                        a.tendon_moment_arm_m;
      const double tc = -model::dorsal_spring_torque(
                            c.dorsal, c.joint_min_rad + s * (c.joint_max_rad - c.joint_min_rad)) /
                        c.tendon_moment_arm_m;
      if (ta > 0) ratio = std::min(ratio, tc / ta);
    }
    out.closing_ratio_min.push_back(ratio);
  }
  out.grasp_angles_rad = t.grasp;
  const model::FingerStatics st = grasp_statics(hand, fi, sized, t.grasp, out.tendon_tension_n);
  out.contact_force_n.assign(st.contact_force.begin(), st.contact_force.begin() + n);
  out.fingertip_force_n = out.contact_force_n.back();
  out.excursion_m = t.excursion;
  out.excursion_capacity_m = out.pulley_radius_m * t.travel;
  out.servo_torque_nm = out.pulley_radius_m * out.tendon_tension_n;
}

void check_sizing_options(const model::Hand& hand, const SizingOptions& opt) {
  if (!(opt.fingertip_force_target_n > 0) || !std::isfinite(opt.fingertip_force_target_n))
    throw std::invalid_argument("sizing: fingertip_force_target_n must be positive");
  if (!(opt.closing_margin >= 0) || !std::isfinite(opt.closing_margin))
    throw std::invalid_argument("sizing: closing_margin must be ≥ 0");
  if (opt.closing_samples < 1) throw std::invalid_argument("sizing: closing_samples must be ≥ 1");
  if (!(opt.grasp_flexion_fraction >= 0 && opt.grasp_flexion_fraction <= 1))
    throw std::invalid_argument("sizing: grasp_flexion_fraction must lie in [0, 1]");
  if (!(opt.rate_factor >= 1) || !(opt.radius_factor >= 1))
    throw std::invalid_argument("sizing: rate_factor and radius_factor must be ≥ 1");
  if (!(opt.rate_regularization >= 0))
    throw std::invalid_argument("sizing: rate_regularization must be ≥ 0");
  for (const auto& name : opt.fingers)
    if (hand.finger_index(name) < 0) throw std::invalid_argument("sizing: no finger " + name);
}

// The hand as given is x = 1 in the scaled variables (rates and radius), at the tension it needs:
// which constraints it violates before sizing.
void record_before(Problem& problem, FingerSizing& out) {
  // The hand as given is x = 1 in the scaled variables (rates and radius), at that tension.
  std::vector<double> xb(static_cast<size_t>(problem.num_variables()), 1.0);
  xb.back() =
      out.tendon_tension_before_n / problem.tension(std::vector<double>(xb.size(), 1.0).data());
  std::vector<double> g(static_cast<size_t>(problem.num_constraints()));
  double f;
  problem.evaluate(xb.data(), &f, g.data());
  for (size_t i = 0; i < g.size(); ++i) {
    const auto& c = problem.constraints()[i];
    if (g[i] < c.lower - kActiveTol || g[i] > c.upper + kActiveTol)
      out.before_violated.push_back(c.name);
  }
}

// A feasible solution: the sized rates, radius and tension, and what is active there (scaled
// values within kActiveTol of a bound).
void record_solution(Problem& problem, const model::JetNlpResult& r, FingerSizing& out) {
  out.converged = true;
  out.status = r.status;
  const int n = problem.n();
  for (int j = 0; j < n; ++j) out.dorsal_rate_n_per_m.push_back(problem.rate(r.x.data(), j));
  out.pulley_radius_m = problem.radius(r.x.data());
  out.tendon_tension_n = problem.tension(r.x.data());
  // Active constraints and bounds (scaled values within kActiveTol of a bound).
  std::vector<double> g(static_cast<size_t>(problem.num_constraints()));
  double f;
  problem.evaluate(r.x.data(), &f, g.data());
  for (size_t i = 0; i < g.size(); ++i) {
    const auto& c = problem.constraints()[i];
    if (g[i] - c.lower <= kActiveTol || c.upper - g[i] <= kActiveTol) out.active.push_back(c.name);
  }
  const auto& lo = problem.x_lower();
  const auto& hi = problem.x_upper();
  for (int i = 0; i <= n; ++i) {
    const std::string what = i < n ? "rate_" : "radius_";
    const std::string idx = i < n ? "[" + std::to_string(i + 1) + "]" : "";
    if (r.x[i] - lo[i] <= kActiveTol * std::max(1.0, lo[i]))
      out.active.push_back(what + "min" + idx);
    if (hi[i] - r.x[i] <= kActiveTol * std::max(1.0, hi[i]))
      out.active.push_back(what + "max" + idx);
  }
}

// Which single group, relaxed, makes the finger sizeable? Those are the blockers; and the most
// fingertip force the finger can reach.
void diagnose_infeasible(const Problem& problem, const SizingOptions& opt, FingerSizing& out) {
  // Which single group, relaxed, makes the finger sizeable? Those are the blockers.
  std::vector<Group> groups;
  for (const auto& c : problem.constraints())
    if (std::find(groups.begin(), groups.end(), c.group) == groups.end()) groups.push_back(c.group);
  for (Group g : groups) {
    Problem relaxed = problem;
    relaxed.relax(g);
    const model::JetNlpResult rr = solve(relaxed, opt);
    if (rr.success && max_violation(relaxed, rr.x) <= 1e-7) out.blocking.push_back(group_name(g));
  }
  Problem relaxed = problem;
  relaxed.relax_variable_bounds();
  const model::JetNlpResult rr = solve(relaxed, opt);
  if (rr.success && max_violation(relaxed, rr.x) <= 1e-7) out.blocking.push_back("variable_bounds");
  if (out.blocking.empty()) out.blocking.push_back("no single group (several together)");
  Problem most = problem;
  most.maximize_fingertip_force();
  const model::JetNlpResult rm = solve(most, opt);
  if (rm.success && max_violation(most, rm.x) <= 1e-7)
    out.fingertip_force_max_n = -rm.objective * opt.fingertip_force_target_n;
}

}  // namespace

SizingResult size_springs_and_tendons(const model::Hand& hand, const SizingOptions& opt) {
  check_sizing_options(hand, opt);

  SizingResult result;
  result.sized_hand = hand;
  result.converged = true;
  for (int fi = 0; fi < static_cast<int>(hand.fingers.size()); ++fi) {
    const model::Finger& finger = hand.fingers[static_cast<size_t>(fi)];
    if (!opt.fingers.empty() &&
        std::find(opt.fingers.begin(), opt.fingers.end(), finger.name) == opt.fingers.end())
      continue;
    Problem problem(hand, fi, opt);
    const Problem::Tables& t = problem.tables();
    FingerSizing out;
    out.finger = finger.name;
    for (const auto& p : finger.phalanges)
      out.dorsal_rate_before_n_per_m.push_back(p.dorsal.rate_n_per_m);
    out.pulley_radius_before_m = finger.tendon_pulley_radius_m;
    out.tendon_tension_before_n = tension_needed(t, out.dorsal_rate_before_n_per_m, opt);
    out.servo_torque_before_nm = out.pulley_radius_before_m * out.tendon_tension_before_n;
    record_before(problem, out);
    if (hand.control.max_fingertip_force_n > 0 &&
        opt.fingertip_force_target_n > hand.control.max_fingertip_force_n) {
      out.status = "Infeasible: fingertip_force_target_n " +
                   fmt("%.4g", opt.fingertip_force_target_n) +
                   " N exceeds control.max_fingertip_force_n " +
                   fmt("%.4g", hand.control.max_fingertip_force_n) + " N";
      out.blocking = {"control.max_fingertip_force_n"};
    } else {
      const model::JetNlpResult r = solve(problem, opt);
      out.iterations = r.iterations;
      const bool feasible = r.success && !r.x.empty() && max_violation(problem, r.x) <= 1e-7;
      if (feasible) {
        record_solution(problem, r, out);
      } else {
        out.status = "Infeasible: " + r.status;
        if (opt.diagnose_infeasible) diagnose_infeasible(problem, opt, out);
        std::string b;
        for (const auto& s : out.blocking) b += (b.empty() ? "" : ", ") + s;
        if (!b.empty()) out.status += " (blocking: " + b + ")";
        if (out.fingertip_force_max_n >= 0)
          out.status += "; the finger reaches at most " + fmt("%.4g", out.fingertip_force_max_n) +
                        " N of fingertip force";
      }
    }

    if (out.converged) {
      model::Finger& sized = result.sized_hand.fingers[static_cast<size_t>(fi)];
      for (size_t j = 0; j < sized.phalanges.size(); ++j)
        sized.phalanges[j].dorsal.rate_n_per_m = out.dorsal_rate_n_per_m[j];
      sized.tendon_pulley_radius_m = out.pulley_radius_m;
      fill_physics(out, hand, fi, sized, t);
    } else {
      // Report the unsized finger's physics at its "before" tension.
      out.dorsal_rate_n_per_m = out.dorsal_rate_before_n_per_m;
      out.pulley_radius_m = out.pulley_radius_before_m;
      out.tendon_tension_n = out.tendon_tension_before_n;
      fill_physics(out, hand, fi, finger, t);
      if (result.converged) result.status = finger.name + ": " + out.status;
      result.converged = false;
    }
    result.fingers.push_back(std::move(out));
  }
  if (result.converged) result.status = "ok";
  return result;
}

}  // namespace foldhand::optimize::sizing
