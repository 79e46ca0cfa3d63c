#pragma once
// Spring/tendon sizing (issue #6, Ipopt sub-problem): per finger, choose the dorsal extension
// spring rates k_j (one per flexion joint) and the servo pulley radius R, with the operating
// tendon tension T as a third kind of variable, so that the finger closes proximal-first and
// presses on the object with at least a target fingertip force, using the least servo torque R·T.
//
// The model (optimize/sizing/README.md states it in full):
//  * Joint torque (finger statics, MODEL-NOTES §2): τ_j = T·r_j + τ_dorsal,j(θ_j), with the dorsal
//    spring of Eq. 3, τ_dorsal,j = −k_j (l_j(θ) − l_j0)·dl_j/dθ. It is linear in k_j, so
//    τ_dorsal,j = k_j·u_j(θ) with u_j the torque per unit rate (≤ 0: it resists flexion), computed
//    once per sampled angle by the model's own double function (model/statics/dorsal_spring.hpp
//    with k = 1). Every constraint below is then linear in (k, T) and the Jets carry the exact
//    derivatives through the linear combinations and the bilinear servo torque R·T.
//  * Free closing (no contact, decoupled joints with constant moment arms): joint j sits where
//    T·r_j = −k_j·u_j(θ_j), so the tension that brings it to a fraction s of its range is
//    T_j(s) = −k_j·u_j(θ_j(s))/r_j. Proximal-first: T_{j+1}(s) ≥ (1 + margin)·T_j(s) at sampled
//    s ∈ [0, 1]; s = 0 is the start threshold T*_j (which joint moves first), s > 0 keeps the
//    proximal joint ahead in normalised flexion through the whole closing motion.
//  * Full closing: T·r_j ≥ −k_j·u_j(θ_max,j): at the operating tension every joint reaches its
//    limit in free motion.
//  * Fingertip force: at a reference enveloping grasp (every phalanx touching, joints at a stated
//    fraction of their range, or given angles) the virtual-work statics J_cᵀ f = τ
//    (model/statics/finger_statics.hpp) give f = a_T·T + Σ_j a_j·k_j; require f_distal ≥ target
//    (and optionally f_k ≥ 0 for every phalanx: no ejection).
//  * Servo: R·T ≤ stall torque; T ≤ control.max_tendon_tension_n; tendon excursion to close the
//    finger Σ r_j (θ_max,j − θ_min,j) ≤ R·travel (so R cannot shrink to zero).
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "model/hand/hand.hpp"
#include "model/solvers/jet_nlp.hpp"

namespace foldhand::optimize::sizing {

struct SizingOptions {
  // Distal contact force to reach at the reference grasp. Default: the paper's thumb force setpoint
  // of 200 g (Sec. IV.B) rounded up to 2 N.
  double fingertip_force_target_n = 2.0;
  // Relative margin of the proximal-first ordering: T_{j+1}(s) ≥ (1 + margin)·T_j(s).
  double closing_margin = 0.1;
  // Sampled fractions of the closing motion, s = 0, 1/(n−1), …, 1 (≥ 1; 1 checks only s = 0).
  int closing_samples = 5;
  // Reference grasp: every joint at this fraction of its range, unless `grasp_angles_rad` names the
  // finger (one angle per flexion joint).
  double grasp_flexion_fraction = 0.5;
  std::map<std::string, std::vector<double>> grasp_angles_rad;
  // Bounds: the hand's current value ÷/× the factor unless given explicitly (then for every joint
  // and finger).
  double rate_factor = 4.0;
  double radius_factor = 2.0;
  std::optional<double> rate_min_n_per_m, rate_max_n_per_m;
  std::optional<double> radius_min_m, radius_max_m;
  bool require_full_closing = true;  // T·r_j ≥ spring torque at θ_max (the finger closes fully)
  bool require_no_ejection = false;  // f_k ≥ 0 for every phalanx at the reference grasp
  // Tie-break only: + w·Σ_j ln²(k_j/k_j,current) in units of the servo's stall torque, so rates the
  // servo torque does not decide stay near the hand's values (0: pure servo torque).
  double rate_regularization = 1e-4;
  std::vector<std::string> fingers;  // names to size; empty: every finger
  double tolerance = 1e-9;           // Ipopt tol (on the scaled problem)
  int max_iterations = 500;
  bool diagnose_infeasible = true;  // re-solve with each constraint group relaxed to name blockers
};

struct FingerSizing {
  std::string finger;
  std::vector<double> dorsal_rate_n_per_m;  // sized k_j, proximal first
  double pulley_radius_m = 0;
  double tendon_tension_n = 0;  // operating tension at the reference grasp
  double servo_torque_nm = 0;   // R·T
  // The hand as given, with the least tension that meets the same force and closing requirements
  // (its own rates and radius; no ordering requirement): the "before" of a report.
  std::vector<double> dorsal_rate_before_n_per_m;
  double pulley_radius_before_m = 0;
  double tendon_tension_before_n = 0;
  double servo_torque_before_nm = 0;
  std::vector<std::string> before_violated;  // constraints the hand as given breaks at that tension
  std::vector<double> threshold_tension_n;   // T*_j: tension at which joint j starts to flex
  std::vector<double> closing_ratio_min;     // per pair j<j+1: min over samples of T_{j+1}/T_j
  std::vector<double> grasp_angles_rad;      // reference grasp posture
  std::vector<double> contact_force_n;       // per phalanx at the reference grasp, at T
  double fingertip_force_n = 0;              // distal contact force achieved
  double excursion_m = 0;                    // Σ r_j Δθ_j
  double excursion_capacity_m = 0;           // R·travel
  std::vector<std::string> active;           // active constraints and bounds, by name
  std::vector<std::string> blocking;         // when infeasible: constraint groups that block
  double fingertip_force_max_n = -1;  // when infeasible: the most the finger can reach (−1: none)
  bool converged = false;
  std::string status;  // Ipopt's status, or "Infeasible: …" from the checks
  int iterations = 0;
};

struct SizingResult {
  std::vector<FingerSizing> fingers;
  bool converged = false;  // every sized finger converged
  std::string status;      // "ok" or the first failing finger's status, named
  model::Hand sized_hand;  // copy of the input with the sized rates and radii written back
};

// Throws std::invalid_argument for malformed options (non-positive target, unknown finger names…).
// An infeasible target is not an exception: the finger's status says so and names the blockers.
SizingResult size_springs_and_tendons(const model::Hand& hand, const SizingOptions& opt = {});

// ---- The per-finger program, exposed for tests (KKT and gradient checks) ----

// Constraint groups (the diagnosis relaxes one group at a time).
enum class Group {
  kFingertipForce,
  kNoEjection,
  kProximalFirst,
  kFullClosing,
  kServoStall,
  kTensionMax,
  kExcursion,
};
const char* group_name(Group g);

struct SizingConstraint {
  Group group;
  std::string name;
  double lower, upper;  // on the scaled value (±inf for none)
};

// Variables (scaled): x = [k_1/k_1,ref … k_n/k_n,ref, R/R_ref, T/T_ref]; refs are the hand's
// current rates and radius and control.max_tendon_tension_n. Objective: R·T / stall torque (+ the
// tie-break). Constraints are each divided by a reference of their own units (listed in .cpp).
class FingerSizingProblem {
 public:
  FingerSizingProblem(const model::Hand& hand, int finger, const SizingOptions& opt);

  int num_variables() const { return n_ + 2; }
  int num_constraints() const { return static_cast<int>(constraints_.size()); }
  const std::vector<SizingConstraint>& constraints() const { return constraints_; }
  const std::vector<double>& x_lower() const { return x_lo_; }
  const std::vector<double>& x_upper() const { return x_hi_; }
  std::vector<double> start() const;  // the hand's values, clamped into the bounds

  template <typename T>
  void evaluate(const T* x, T* objective, T* g) const;

  // Unscaled views of a scaled x.
  double rate(const double* x, int j) const { return x[j] * k_ref_[j]; }
  double radius(const double* x) const { return x[n_] * r_ref_; }
  double tension(const double* x) const { return x[n_ + 1] * t_ref_; }

  int n() const { return n_; }
  // Tables the constraints are built from (public for tests: they are recomputed there from the
  // model functions independently).
  struct Tables {
    std::vector<double> moment_arm;                   // r_j
    std::vector<double> u_max;                        // u_j(θ_max,j)
    std::vector<std::vector<double>> u_closing;       // [sample][j] u_j(θ_j(s))
    std::vector<double> samples;                      // s values
    std::vector<double> force_per_tension;            // a_T[k]
    std::vector<std::vector<double>> force_per_rate;  // [j][k] a_j[k]
    std::vector<double> grasp;                        // θ_g
    double excursion = 0, travel = 0, stall = 0, tension_max = 0, target = 0, margin = 0;
  };
  const Tables& tables() const { return tab_; }

 private:
  int n_ = 0;
  Tables tab_;
  std::vector<double> k_ref_, k_cur_;
  double r_ref_ = 0, t_ref_ = 0;
  double regularization_ = 0;
  std::vector<double> x_lo_, x_hi_;  // scaled variable bounds
  std::vector<SizingConstraint> constraints_;
  // Per constraint, what evaluate computes (parallel to constraints_).
  enum class Kind { kForce, kProximal, kClosing, kStall, kTension, kExcursion };
  struct Row {
    Kind kind;
    int a = 0, b = 0;  // force: phalanx a; proximal: pair (a, a+1) at sample b; closing: joint a
    double scale = 1;  // the row's value is divided by this
  };
  std::vector<Row> rows_;
  void add_row(Row r, Group g, std::string name, double lower, double upper);

 public:
  // Relax every row of a group (bounds to ±inf), or widen the variable bounds; for the diagnosis.
  void relax(Group g);
  void relax_variable_bounds();
  // Turn the program into "largest distal contact force under every other constraint" (objective
  // −f_distal/target, fingertip-force row relaxed): how far an infeasible target is out of reach.
  void maximize_fingertip_force();

 private:
  bool maximize_force_ = false;
};

// Written once for double and ceres::Jet (the solver's exact gradient and Jacobian).
template <typename T>
void FingerSizingProblem::evaluate(const T* x, T* objective, T* g) const {
  using std::log;
  const int n = n_;
  std::vector<T> k(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) k[j] = x[j] * T(k_ref_[j]);
  const T radius = x[n] * T(r_ref_);
  const T tension = x[n + 1] * T(t_ref_);
  // Servo torque R·T in units of the stall torque, plus the tie-break on the rates.
  T f = radius * tension / T(tab_.stall);
  if (maximize_force_) {
    f = T(tab_.force_per_tension[n - 1]) * tension;
    for (int j = 0; j < n; ++j) f = f + T(tab_.force_per_rate[j][n - 1]) * k[j];
    f = -f / T(tab_.target);
  } else if (regularization_ > 0)
    for (int j = 0; j < n; ++j) {
      const T l = log(k[j] / T(k_cur_[j]));
      f = f + T(regularization_) * l * l;
    }
  *objective = f;
  for (size_t i = 0; i < rows_.size(); ++i) {
    const Row& r = rows_[i];
    T v = T(0);
    switch (r.kind) {
      case Kind::kForce: {  // f_a = a_T[a]·T + Σ_j a_j[a]·k_j (virtual-work statics, linear)
        v = T(tab_.force_per_tension[r.a]) * tension;
        for (int j = 0; j < n; ++j) v = v + T(tab_.force_per_rate[j][r.a]) * k[j];
        break;
      }
      case Kind::kProximal: {  // T_{a+1}(s) − (1 + margin)·T_a(s), T_j(s) = −k_j u_j(θ_j(s))/r_j
        const auto& u = tab_.u_closing[r.b];
        const int a = r.a;
        v = k[a + 1] * T(-u[a + 1] / tab_.moment_arm[a + 1]) -
            T(1 + tab_.margin) * k[a] * T(-u[a] / tab_.moment_arm[a]);
        break;
      }
      case Kind::kClosing:  // T·r_a + k_a·u_a(θ_max) ≥ 0: the joint reaches its limit
        v = tension * T(tab_.moment_arm[r.a]) + k[r.a] * T(tab_.u_max[r.a]);
        break;
      case Kind::kStall:
        v = radius * tension;
        break;
      case Kind::kTension:
        v = tension;
        break;
      case Kind::kExcursion:  // R·travel − Σ r_j Δθ_j ≥ 0
        v = radius * T(tab_.travel) - T(tab_.excursion);
        break;
    }
    g[i] = v / T(r.scale);
  }
}

// Ipopt on one finger's program (exact Jet first derivatives, L-BFGS Hessian), from start().
model::JetNlpResult solve_finger_problem(const FingerSizingProblem& p, const SizingOptions& opt);

}  // namespace foldhand::optimize::sizing
