#pragma once
// Following the path of equilibria (items 2, 3 and 5 of inhand_simulation.hpp): one solve of the
// equilibrium with sticking anchors (Ceres LM on EquilibriumResidual), the sliding contacts'
// anchors moved onto their cones after it, continuation in a parameter (palm row or thumb
// command) with the increment halved on a failed solve, and the overdamped relaxation that finds
// the next equilibrium past a snap. Every solve counts against a budget.
#include <array>
#include <cmath>
#include <functional>
#include <string>

#include "model/inhand/contact_law.hpp"
#include "model/inhand/equilibrium_residual.hpp"
#include "model/inhand/finger_model.hpp"
#include "model/inhand/state_view.hpp"

namespace foldhand::model::inhand {

// Equilibrium solves left to the present phase (InHandOptions::solve_budget): a candidate or
// palm path that keeps snapping is given up rather than followed for hours.
struct SolveBudget {
  long left = 0, size = 0;
  std::string phase;
  void set(long n, const std::string& what) {
    left = size = std::max(1L, n);
    phase = what;
  }
};

class EquilibriumPath {
 public:
  // `fingers` and `P` belong to the caller, who may change them between solves.
  EquilibriumPath(const Fingers& fingers, const ContactParams& P, const InHandOptions& opt)
      : fingers_(fingers), P_(P), opt_(opt) {}

  // The state: the instant's inputs, the unknowns, the last evaluation.
  Instant s;
  StateVector x{};  // p, w (always 0 between solves), β, θ, T (state_view.hpp)
  StateView<double> state() { return StateView<double>(x.data()); }
  StateView<const double> state() const { return StateView<const double>(x.data()); }
  std::array<ContactEval<double>, kF> contacts{};
  std::array<bool, kF> sliding{};
  double residual = 0, max_residual = 0, cone = 0;
  bool lifted = false;  // gravity on: the table no longer supports the object
  int solves = 0;
  int snaps = 0;     // equilibria reached by relax()
  std::string lost;  // why the last failed operation lost the grasp
  SolveBudget budget;
  // The force loop's update, run after each pseudo-time step of relax() (one PD period: without
  // it the thumb is held and the grasp only loosens).
  std::function<void()> on_relax_step;

  bool out_of_budget();
  // Equilibrium with stick/slip; false (and `lost` says why) when the grasp is lost.
  bool solve();
  // One Ceres solve with the anchors held; with x_prev, one backward-Euler step of relax().
  bool solve_fixed_anchors(const StateVector* x_prev = nullptr, double damping_scale = 1);
  void evaluate();  // residual, contacts and cone ratio of the present x
  void update_sliding_anchors();
  bool relax();  // overdamped motion to the equilibrium past a snap
  // How the bases moved since `from`, for the report of a snap.
  std::string base_motion(const StateVector& from) const;
  // The equilibrium residual of the present instant (palm, anchors, command).
  EquilibriumResidual residual_function() const;

  // Continuation from the current equilibrium to the one at parameter value `to`: `set` applies
  // a value (palm row or thumb command), in `parts` solves of equal size. A failed solve is
  // retried from the last equilibrium with the increment halved (down to 1/64): LM started too
  // far from the next equilibrium can stall where contacts switch between sticking and sliding.
  template <typename Set>
  bool continuation(double from, double to, int parts, Set set);

 private:
  const Fingers& fingers_;
  const ContactParams& P_;
  const InHandOptions& opt_;
};

template <typename Set>
bool EquilibriumPath::continuation(double from, double to, int parts, Set set) {
  double step = (to - from) / std::max(1, parts);
  const double min_step = step / 64;
  double at = from;
  while (std::abs(to - at) > 1e-15 * std::max(1.0, std::abs(to))) {
    const double next = std::abs(to - at) <= std::abs(step) ? to : at + step;
    const Instant s_keep = s;
    const StateVector x_keep = x;
    const std::array<bool, kF> slide_keep = sliding;
    set(next);
    if (solve()) {
      at = next;
      continue;
    }
    const std::string why = lost;
    s = s_keep;
    x = x_keep;
    sliding = slide_keep;
    set(at);
    if (budget.left <= 0) {
      evaluate();
      return false;
    }
    if (std::abs(step) <= std::abs(min_step) * (1 + 1e-9)) {
      set(next);
      if (relax()) {  // a snap: the path has no nearby equilibrium
        at = next;
        continue;
      }
      s = s_keep;
      x = x_keep;
      sliding = slide_keep;
      set(at);
      evaluate();
      lost = why + "; " + lost;
      return false;
    }
    step *= 0.5;
  }
  return true;
}

}  // namespace foldhand::model::inhand
