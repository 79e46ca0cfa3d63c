#include "model/palm/palm_equilibrium.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "model/palm/palm_solver.hpp"
#include "model/solvers/jet_nlp.hpp"

namespace foldhand::model::inline palm {
namespace {

constexpr int kMaxMovingFrames = 8;

// The NLP of the header comment over the moving frames' angles.
struct PalmProblem {
  const PalmGeometry& g;
  std::vector<double> budget;  // L_t(closed) + s

  int num_variables() const { return static_cast<int>(g.moving.size()); }
  int num_constraints() const { return static_cast<int>(g.tendons.size()); }

  template <typename T>
  void evaluate(const T* x, T* f, T* c) const {
    std::vector<T> phi(g.frames.size(), T(0));
    for (size_t i = 0; i < g.moving.size(); ++i) phi[static_cast<size_t>(g.moving[i])] = x[i];
    *f = palm_spring_energy(g, phi.data());
    for (size_t t = 0; t < g.tendons.size(); ++t)
      c[t] = tendon_length(g, static_cast<int>(t), phi.data()) - T(budget[t]);
  }
};

// Tendon tensions from the stationarity conditions ∂E/∂φ_j + Σ_t T_t ∂L_t/∂φ_j = z_j (z_j the
// stop reaction, zero on a free frame), with exact derivatives from Jets. On a tendon whose route
// has a free frame, T is determined by it (and equals Ipopt's multiplier). When every frame of
// the route rests on a stop (the closed palm) the split between tendon and stops is indeterminate
// and Ipopt's multiplier is arbitrary there; we report the least tension that holds the frames on
// their compression stops, max_j −(∂E/∂φ_j)/(∂L_t/∂φ_j): what the servo must at least provide.
//
// Whether a tendon whose route rests wholly on stops is taut at all comes from the solver's
// multiplier (`taut[t]` = λ_t > 0).
std::vector<double> tendon_tensions(const PalmGeometry& g, const PalmState& state,
                                    const std::vector<bool>& taut) {
  using J = ceres::Jet<double, kMaxMovingFrames>;
  std::vector<J> phi(g.frames.size());
  std::vector<int> var(g.frames.size(), -1);
  for (size_t i = 0; i < g.moving.size(); ++i)
    var[static_cast<size_t>(g.moving[i])] = static_cast<int>(i);
  for (size_t j = 0; j < g.frames.size(); ++j)
    phi[j] = var[j] >= 0 ? J(state.frame_angles[j], var[j]) : J(state.frame_angles[j]);
  const J energy = palm_spring_energy(g, phi.data());
  constexpr double kOnStop = 1e-7;  // rad
  std::vector<double> out;
  for (size_t t = 0; t < g.tendons.size(); ++t) {
    const J len = tendon_length(g, static_cast<int>(t), phi.data());
    double free_sum = 0, hold = 0;
    int free_count = 0;
    for (int j : g.tendons[t].route) {
      if (var[static_cast<size_t>(j)] < 0) continue;
      const int i = var[static_cast<size_t>(j)];
      const double de = energy.v[i], dl = len.v[i];
      if (std::abs(dl) < 1e-12) continue;
      const auto& f = g.frames[static_cast<size_t>(j)];
      const double a = state.frame_angles[static_cast<size_t>(j)];
      if (a > f.min + kOnStop && a < f.max - kOnStop) {
        free_sum += -de / dl;
        ++free_count;
      } else if (a <= f.min + kOnStop && dl > 0) {
        hold = std::max(hold, -de / dl);
      }
    }
    double tension = free_count > 0 ? free_sum / free_count : hold;
    if (free_count == 0 && !taut[t]) tension = 0;  // slack tendon
    out.push_back(std::max(0.0, tension));
  }
  return out;
}

}  // namespace

PalmState closed_palm(const PalmGeometry& g) {
  PalmState s;
  for (const auto& f : g.frames) s.frame_angles.push_back(f.side == 0 ? 0.0 : f.min);
  return s;
}

PalmState open_palm(const PalmGeometry& g) {
  PalmState s;
  for (const auto& f : g.frames) s.frame_angles.push_back(f.side == 0 ? 0.0 : f.max);
  return s;
}

std::vector<double> closed_tendon_lengths(const PalmGeometry& g) {
  const PalmState c = closed_palm(g);
  std::vector<double> out;
  for (size_t t = 0; t < g.tendons.size(); ++t)
    out.push_back(tendon_length(g, static_cast<int>(t), c.frame_angles.data()));
  return out;
}

double full_release(const PalmGeometry& g) {
  const PalmState o = open_palm(g);
  const auto closed = closed_tendon_lengths(g);
  double s = 0;
  for (size_t t = 0; t < g.tendons.size(); ++t)
    s = std::max(s, tendon_length(g, static_cast<int>(t), o.frame_angles.data()) - closed[t]);
  return s;
}

namespace {

// Frame angles, energy, slacks and tensions of the equilibrium at the moving frames' angles `x`.
PalmEquilibrium finish_equilibrium(const PalmGeometry& g, const std::vector<double>& budget,
                                   const std::vector<double>& x,
                                   const std::vector<bool>& taut_if_on_stops) {
  PalmEquilibrium eq;
  eq.state.frame_angles.assign(g.frames.size(), 0.0);
  for (size_t i = 0; i < g.moving.size(); ++i) {
    // Ipopt stays within the bounds up to its tolerance; clamp the last ulps.
    const auto& f = g.frames[static_cast<size_t>(g.moving[i])];
    eq.state.frame_angles[static_cast<size_t>(g.moving[i])] = std::clamp(x[i], f.min, f.max);
  }
  eq.energy_j = palm_spring_energy(g, eq.state.frame_angles.data());
  const std::vector<double> tensions = tendon_tensions(g, eq.state, taut_if_on_stops);
  double total = 0;
  for (size_t t = 0; t < g.tendons.size(); ++t) {
    eq.tendon_tension_n.push_back(tensions[t]);
    eq.tendon_slack_m.push_back(std::max(
        0.0, budget[t] - tendon_length(g, static_cast<int>(t), eq.state.frame_angles.data())));
    total += tensions[t];
  }
  eq.servo_torque_nm = g.pulley_radius * total;
  return eq;
}

void check_size(const PalmGeometry& g) {
  if (g.moving.size() > static_cast<size_t>(kMaxMovingFrames)) {
    throw std::runtime_error("palm equilibrium: at most " + std::to_string(kMaxMovingFrames) +
                             " moving frames are supported");
  }
}

// A fixed palm (only side-0 frames): one posture, nothing to solve.
PalmEquilibrium fixed_palm_equilibrium(const PalmGeometry& g, double release_m) {
  PalmEquilibrium eq;
  eq.state = closed_palm(g);
  eq.energy_j = palm_spring_energy(g, eq.state.frame_angles.data());
  for (size_t t = 0; t < g.tendons.size(); ++t) {
    eq.tendon_tension_n.push_back(0.0);
    eq.tendon_slack_m.push_back(std::max(0.0, release_m));
  }
  return eq;
}

std::vector<double> budgets(const PalmGeometry& g, double release_m) {
  std::vector<double> b = closed_tendon_lengths(g);
  for (double& v : b) v += release_m;
  return b;
}

// The warm start, or mid-travel.
std::vector<double> start_point(const PalmGeometry& g, const PalmState* start) {
  std::vector<double> x0;
  for (int j : g.moving) {
    const auto& f = g.frames[static_cast<size_t>(j)];
    x0.push_back(start ? start->frame_angles[static_cast<size_t>(j)] : 0.5 * (f.min + f.max));
  }
  return x0;
}

}  // namespace

PalmEquilibrium solve_palm_equilibrium_ipopt(const PalmGeometry& g, double release_m,
                                             const PalmState* start, double tolerance) {
  check_size(g);
  PalmProblem problem{g, budgets(g, release_m)};
  if (g.moving.empty()) return fixed_palm_equilibrium(g, release_m);

  JetNlpBounds bounds;
  for (int j : g.moving) {
    const auto& f = g.frames[static_cast<size_t>(j)];
    bounds.x_lower.push_back(f.min);
    bounds.x_upper.push_back(f.max);
  }
  bounds.g_lower.assign(g.tendons.size(), -kNoBound);
  bounds.g_upper.assign(g.tendons.size(), 0.0);

  // Ipopt pushes the start inside the bounds.
  JetNlpOptions options;
  options.tolerance = tolerance;
  const JetNlpResult r =
      solve_jet_nlp<kMaxMovingFrames>(problem, bounds, start_point(g, start), options);
  if (!r.success) {
    throw std::runtime_error("palm equilibrium did not converge at release " +
                             std::to_string(release_m * 1e3) + " mm: " + r.status);
  }
  std::vector<bool> taut;
  for (double l : r.lambda) taut.push_back(l > 0);
  PalmEquilibrium eq = finish_equilibrium(g, problem.budget, r.x, taut);
  eq.iterations = r.iterations;
  eq.solver = PalmSolver::kIpopt;
  return eq;
}

PalmEquilibrium solve_palm_equilibrium(const PalmGeometry& g, double release_m,
                                       const PalmState* start) {
  check_size(g);
  if (g.moving.empty()) return fixed_palm_equilibrium(g, release_m);
  const std::vector<double> budget = budgets(g, release_m);
  const PalmSqpResult r = solve_palm_sqp(g, budget, start_point(g, start));
  // The dense solver declines what it was not sized for or did not converge on (an infeasible
  // step subproblem far from the solution); Ipopt, slower, takes those.
  if (!r.converged) return solve_palm_equilibrium_ipopt(g, release_m, start);
  // At a KKT point a tendon holding a frame on its compression stop against its spring has
  // λ_t > 0 whatever the split with the stops (the stop can only push the frame open), so the
  // multiplier tells taut from slack here as well.
  std::vector<bool> taut;
  for (double l : r.lambda) taut.push_back(l > 0);
  PalmEquilibrium eq = finish_equilibrium(g, budget, r.x, taut);
  eq.iterations = r.iterations;
  eq.solver = PalmSolver::kDenseSqp;
  return eq;
}

}  // namespace foldhand::model::inline palm
