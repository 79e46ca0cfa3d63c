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
};

struct Feasibility {
  bool feasible = false;
  double residual_n = 0;      // ‖residual‖ at the returned t
  double total_normal_n = 0;  // Σ f_n
  int iterations = 0;
  std::vector<Eigen::Vector3d> tangential_n;  // t_n
};

Feasibility wrench_balance(const std::vector<LoadedContact>& contacts,
                           const std::vector<BaseJoint>& bases, const Eigen::Vector3d& center,
                           const FeasibilityOptions& options);

}  // namespace foldhand::model::grasp
