// Following the path of equilibria (equilibrium_path.hpp).
#include "model/inhand/equilibrium_path.hpp"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <algorithm>
#include <cstdio>

namespace foldhand::model::inhand {

bool EquilibriumPath::out_of_budget() {
  if (budget.left > 0) return false;
  lost = "gave up after " + std::to_string(budget.size) + " equilibrium solves " + budget.phase +
         " (InHandOptions::solve_budget)";
  return true;
}

bool EquilibriumPath::solve_fixed_anchors(const StateVector* x_prev, double damping_scale) {
  EquilibriumResidual* fn = new EquilibriumResidual(residual_function());
  fn->x_prev = x_prev;
  fn->damping_scale = damping_scale;
  ceres::Problem::Options po;
  ceres::Problem problem(po);
  problem.AddResidualBlock(
      new ceres::AutoDiffCostFunction<EquilibriumResidual, kEqVars, kEqVars>(fn), nullptr,
      x.data());
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 200;
  so.function_tolerance = 1e-20;
  so.gradient_tolerance = 1e-30;
  so.parameter_tolerance = 1e-16;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  // Stop once the residual is far below the accepted tolerance: LM would otherwise spend as many
  // iterations again polishing round-off (≈ 12 to converge, then ≈ 20 rejected or tiny steps).
  struct EnoughCallback : ceres::IterationCallback {
    double cost = 0;
    ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
      return it.cost <= cost ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
    }
  } enough;
  const double r_stop = 1e-3 * opt_.residual_tolerance_n;  // 1e-11 N
  enough.cost = 0.5 * r_stop * r_stop;
  so.callbacks.push_back(&enough);
  ceres::Solver::Summary sum;
  ceres::Solve(so, &problem, &sum);
  ++solves;
  --budget.left;
  // Fold the rotation increment into the orientation so w stays 0 between solves.
  StateView<double> v = state();
  const double* w = v.rotation();
  double rm[9];
  ceres::AngleAxisToRotationMatrix(w, ceres::ColumnMajorAdapter3x3(rm));
  const Eigen::Map<const Eigen::Matrix3d> dr(rm);
  s.orientation = (dr * s.orientation).eval();
  for (int j = 0; j < 3; ++j) v.rotation()[j] = 0;
  // Joints are unknowns of the solve: keep the posture record in step with them.
  for (int i = 0; i < kF; ++i)
    for (int k = 0; k < fingers_[i].chain.n; ++k) s.theta[i][k] = v.joint(i, k);
  evaluate();
  return residual <= opt_.residual_tolerance_n;
}

EquilibriumResidual EquilibriumPath::residual_function() const {
  EquilibriumResidual fn;
  fn.fingers = &fingers_;
  fn.s = &s;
  fn.P = &P_;
  for (int i = 0; i < kF; ++i)
    base_axis(fingers_[i].chain, s.phi[i], fn.axis_point[i], fn.axis_dir[i]);
  return fn;
}

void EquilibriumPath::evaluate() {
  const EquilibriumResidual fn = residual_function();
  std::array<double, kEqVars> res{};
  fn(x.data(), res.data());
  residual = Eigen::Map<Eigen::Matrix<double, kEqVars, 1>>(res.data()).norm();
  const Eigen::Vector3d o = state().center_vector();
  const double w0[3] = {0, 0, 0};
  cone = 0;
  for (int i = 0; i < kF; ++i) {
    const auto q = joint_vector(fingers_[i].chain, s.phi[i], state().base(i), s.theta[i]);
    Eigen::Vector3d t, n;
    pad(fingers_[i].chain, q.data(), t, n);
    contacts[i] = eval_contact(P_, o, w0, s.orientation, s.anchor_body[i], t);
    if (contacts[i].f_n > 0)
      cone = std::max(cone, contacts[i].f_t.norm() / (P_.mu * contacts[i].f_n));
  }
}

void EquilibriumPath::update_sliding_anchors() {
  // Sliding contacts: the anchor follows the pad so that the tangential spring sits exactly on
  // the cone (the path memory of Coulomb friction).
  const Eigen::Vector3d o = state().center_vector();
  for (int i = 0; i < kF; ++i) {
    const ContactEval<double>& c = contacts[i];
    if (!c.saturated || !(c.f_n > 0)) continue;
    sliding[i] = true;
    const Eigen::Vector3d s_t_new = c.f_t / P_.k_t;
    const Eigen::Vector3d a = o + P_.r * (c.point - s_t_new - o).normalized();
    s.anchor_body[i] = s.orientation.transpose() * (a - o);
  }
}

// Past a limit point of the equilibrium path (a snap: e.g. a compliant base leaving its stop)
// the next equilibrium is not near the last one. It is found by pseudo-time steps of overdamped
// motion, each a well-posed solve with viscous terms (EquilibriumResidual::x_prev), sliding
// anchors updated after each, until the state stops moving; then an equilibrium solve.
bool EquilibriumPath::relax() {
  const StateVector start = x;
  const Eigen::Matrix3d orientation_start = s.orientation;
  for (int it = 0; it < 400; ++it) {
    if (out_of_budget()) return false;
    const StateVector prev = x;
    // Backward-Euler steps whose size grows while the motion settles (damping ×0.8 per step,
    // down to 10⁻⁴ of the skin's stiffness), so the end converges like an equilibrium solve.
    solve_fixed_anchors(&prev, std::max(1e-4, std::pow(0.8, it)));
    update_sliding_anchors();
    // The force loop keeps running while the grasp moves (on_relax_step).
    if (on_relax_step) on_relax_step();
    const StateView<const double> now(x.data()), before(prev.data());
    double move = 0;
    for (int j = 0; j < 3; ++j) move = std::max(move, std::abs(now.center(j) - before.center(j)));
    for (int i = 0; i < kF; ++i)
      move = std::max(move, std::abs(now.base(i) - before.base(i)) * fingers_[i].lever_m);
    if (lifted)
      for (int i = 0; i < kF; ++i)
        if (!(contacts[i].delta > 0)) {
          lost = "contact of " + fingers_[i].finger->name + " opened after a snap (" +
                 base_motion(start) + ")";
          return false;
        }
    if (move < 1e-9) break;
  }
  const bool ok = solve();
  if (!ok) return false;
  ++snaps;
  if (lifted) {  // a held sphere that the snap carried or spun too far is lost (InHandOptions)
    const StateView<const double> then(start.data());
    const double moved = (state().center_vector() - then.center_vector()).norm();
    const Eigen::Matrix3d turn = s.orientation * orientation_start.transpose();
    const double angle = std::acos(std::clamp(0.5 * (turn.trace() - 1), -1.0, 1.0));
    if (moved > opt_.snap_slip_limit_m || angle > opt_.snap_turn_limit_deg * kDeg) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "the sphere slipped in a snap (moved %.1f mm, turned %.1f deg; %.0f mm and "
                    "%.0f deg allowed) (",
                    moved * 1e3, angle / kDeg, opt_.snap_slip_limit_m * 1e3,
                    opt_.snap_turn_limit_deg);
      lost = buf + base_motion(start) + ")";
      return false;
    }
  }
  return true;
}

// How the compliant bases moved since `from` (a snap's report): "base angles thumb -7.8 deg ->
// -18.6 deg (on its stop), …" — which base swung and which reached a stop plate.
std::string EquilibriumPath::base_motion(const StateVector& from) const {
  std::string out = "base angles";
  char buf[96];
  const StateView<const double> now = state(), then(from.data());
  for (int i = 0; i < kF; ++i) {
    const FingerChain& ch = fingers_[i].chain;
    const double b = now.base(i);
    const bool stop = b <= ch.base_min + 1e-9 || b >= ch.base_max - 1e-9;
    std::snprintf(buf, sizeof buf, "%s %s %.1f deg -> %.1f deg%s", i ? "," : "",
                  fingers_[i].finger->name.c_str(), then.base(i) / kDeg, b / kDeg,
                  stop ? " (on its stop)" : "");
    out += buf;
  }
  return out;
}

bool EquilibriumPath::solve() {
  if (out_of_budget()) return false;
  if (!solve_fixed_anchors()) {
    char buf[64];  // %.3g: a residual just above the 1e-8 N tolerance must not print as 0.000000
    std::snprintf(buf, sizeof buf, "no equilibrium (residual %.3g N)", residual);
    lost = buf;
    return false;
  }
  max_residual = std::max(max_residual, residual);
  // Once lifted, the object is held by the three contacts only: an open one drops it.
  for (int i = 0; i < kF; ++i)
    if (lifted && !(contacts[i].delta > 0)) {
      lost = "contact of " + fingers_[i].finger->name + " opened";
      return false;
    }
  update_sliding_anchors();
  return true;
}

}  // namespace foldhand::model::inhand
