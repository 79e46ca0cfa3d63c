#pragma once
// Can the object be held in equilibrium by the contact forces the fingers' statics produce?
// (Sec. III.A: "the primary factor for successful grasping is the balance of wrenches".)
//
// The normal forces f_n come from the finger statics; the tangential (friction) forces t_n are
// free within the Coulomb cones ‖t_n‖ ≤ μ f_n. Feasible when some t makes
//   Σ (f_n n_n + t_n) = 0,  Σ (c_n − o) × (f_n n_n + t_n) = 0              (object wrench balance)
//   a_i · Σ_{n ∈ finger i} (c_n − b_i) × (f_n n_n + t_n) = τ_base,i        (compliant base balance)
// hold. We minimise ½‖residual‖² over t with the exact (round) cones by accelerated projected
// gradient (FISTA, Beck & Teboulle 2009), after trying the minimum-norm exact solution; torque rows
// are divided by a characteristic length L (the largest contact distance from o) so all rows are
// forces. Iteration stops early once the residual stalls (< 0.5 % progress in 25 steps) at more
// than twice the target. Feasible when the residual norm is at most `tolerance` × Σ f_n (default
// 1e-3: 0.1 % of the total grip force).
#include <Eigen/Core>
#include <limits>
#include <vector>

namespace foldhand::model::grasp {

struct LoadedContact {
  Eigen::Vector3d position_m;
  Eigen::Vector3d normal;  // unit, into the object
  double normal_force_n = 0;
  int finger = -1;  // index into the bases list, −1 for none
};

struct BaseJoint {
  Eigen::Vector3d point_m;  // a point on the base axis
  Eigen::Vector3d axis;     // unit
  double torque_nm = 0;     // τ_base (spring), to be balanced by the contacts
};

struct FeasibilityOptions {
  double friction_mu = 0.8;
  double tolerance = 1e-3;
  int max_iterations = 400;
  // Stop as soon as a dual certificate proves the minimum residual is above the target (the
  // verdict cannot change; residual_n and tangential_n are then those of the last iterate, not
  // converged). Off by default so residual_n keeps its meaning for callers that report it.
  bool stop_when_certified_infeasible = false;
};

struct Feasibility {
  bool feasible = false;
  double residual_n = 0;      // ‖residual‖ at the returned t
  double total_normal_n = 0;  // Σ f_n
  int iterations = 0;
  bool certified_infeasible = false;          // stopped on the dual certificate
  std::vector<Eigen::Vector3d> tangential_n;  // t_n
};

// Orthonormal tangent basis (e1, e2) of a unit normal n, the one the balance's tangential forces
// are expressed in: e1 = n × (x̂, or ŷ when n is within 26° of x̂) normalised, e2 = n × e1.
void tangent_basis(const Eigen::Vector3d& n, Eigen::Vector3d& e1, Eigen::Vector3d& e2);

Feasibility wrench_balance(const std::vector<LoadedContact>& contacts,
                           const std::vector<BaseJoint>& bases, const Eigen::Vector3d& center,
                           const FeasibilityOptions& options);

// A lower bound on ‖residual(t)‖ over every t inside the cones (the quantity wrench_balance
// minimises), in closed form and without iterating: when it exceeds options.tolerance × Σ f_n the
// balance is infeasible, and wrench_balance would say so too. Built from row blocks that bound the
// residual independently (proof in the .cpp):
//  - force rows: for a unit direction d, every force the cone allows at contact n has
//    d · F_n ≤ h_n(d) = f_n (d·n_n + μ √(1 − (d·n_n)²)), so ‖Σ F_n‖ ≥ −Σ h_n(d);
//  - torque rows: likewise, along the net torque of the normal forces about the object centre;
//  - base row of finger i: a_i · ((c_n − b_i) × F_n) ranges over an interval per contact, so the
//    row is at least the distance of τ_base,i from the sum of those intervals (÷ L).
// Cheap necessary conditions first: the Monte Carlo workspace rejects most postures here.
// With `stop_above`, the blocks' bound is returned as soon as it exceeds stop_above (still a lower
// bound, of fewer blocks): a caller that only compares it with stop_above gets the same verdict.
double wrench_residual_lower_bound(const std::vector<LoadedContact>& contacts,
                                   const std::vector<BaseJoint>& bases,
                                   const Eigen::Vector3d& center, const FeasibilityOptions& options,
                                   double stop_above = std::numeric_limits<double>::infinity());

// A certified lower bound on the same minimum residual, found by a short dual search and no
// eigen-decomposition (the cheap pre-filter before wrench_balance in the grasp workspace): by weak
// duality, for every λ ≠ 0 and every t inside the cones
//   ‖A t − w‖ ≥ (λ·w − Σ_k μ f_k ‖(Aᵀλ)_k‖) / ‖λ‖,
// whatever λ is. We try λ = w and then λ = w − A t at `iterations` steps of projected gradient
// with Nesterov momentum (step from a few power iterations on A Aᵀ: the step only decides how good
// the λ are, never whether the bound holds) and return the largest bound seen (0 when none is
// positive). It stops early once the bound exceeds options.tolerance × Σ f_n (the posture is then
// proved infeasible) or an iterate meets the target. wrench_balance reports feasible only for a t
// inside the cones with residual ≤ tolerance·Σ f_n, so a bound above that (with a 1e-9 margin for
// rounding) means wrench_balance rejects the posture too (tested on many postures of the default
// and variant hands, tests/grasp/grasp_prefilter_test.cpp). Up to 16 rows and 64 contacts (fixed
// storage, no allocation); larger problems return 0 (nothing rejected).
double wrench_dual_bound(const std::vector<LoadedContact>& contacts,
                         const std::vector<BaseJoint>& bases, const Eigen::Vector3d& center,
                         const FeasibilityOptions& options, int iterations = 20);

}  // namespace foldhand::model::grasp
