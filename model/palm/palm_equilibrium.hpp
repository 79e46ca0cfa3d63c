#pragma once
// Quasi-static equilibrium of the folding palm (Sec. II.B; MODEL-NOTES §2 "Palm coupling"):
// for a tendon release s (pulley radius × servo angle), the frame angles φ minimise the torsion
// springs' energy subject to both tendons' length constraints and the stops:
//   min_φ  Σ ½ k (u − (φ_outer − φ_inner))²
//   s.t.   L_t(φ) ≤ L_t(φ_closed) + s   for every palm tendon t   (inextensible, may go slack)
//          φ_min ≤ φ ≤ φ_max                                     (stop plates)
// Solved by a dense SQP with an exact Hessian (model/palm/palm_solver.hpp: ~0.1 ms, the KKT point
// to rounding), with Ipopt (model/solvers/jet_nlp.hpp, exact gradients from Jets, ~15 ms: MUMPS
// set-up per factorisation) as the fallback and as the cross-check oracle in tests.
// The multiplier of a tendon's constraint is its tension (J/m = N).
#include <vector>

#include "model/palm/palm_geometry.hpp"

namespace foldhand::model::inline palm {

// Frame angles of the palm, one per Hand::palm.frames entry (the fixed frame's is 0).
struct PalmState {
  std::vector<double> frame_angles;
};

enum class PalmSolver { kNone, kDenseSqp, kIpopt };

struct PalmEquilibrium {
  PalmState state;
  std::vector<double> tendon_tension_n;  // per palm tendon
  std::vector<double> tendon_slack_m;    // available length − geometric length (≥ 0)
  double energy_j = 0;
  double servo_torque_nm = 0;  // pulley radius × Σ tensions
  int iterations = 0;
  PalmSolver solver = PalmSolver::kNone;  // which solver produced it (kNone: fixed palm)
};

// The closed palm: every frame on its compression stop.
PalmState closed_palm(const PalmGeometry& g);
// The open palm: every frame on its abduction stop.
PalmState open_palm(const PalmGeometry& g);

// Tendon length at the closed palm, per tendon.
std::vector<double> closed_tendon_lengths(const PalmGeometry& g);

// Release at which every frame can reach its abduction stop: max_t (L_t(open) − L_t(closed)).
double full_release(const PalmGeometry& g);

// Solves the equilibrium for a tendon release (m). `start` (frame angles) warm-starts the solver
// (mid-travel without one). The dense SQP first; Ipopt when it declines. Throws
// std::runtime_error when Ipopt does not converge either.
PalmEquilibrium solve_palm_equilibrium(const PalmGeometry& g, double release_m,
                                       const PalmState* start = nullptr);

// The same equilibrium by Ipopt alone (the solver before issue 18; tolerance 1e-10 as then): the
// oracle the dense solver is tested against, and its fallback.
PalmEquilibrium solve_palm_equilibrium_ipopt(const PalmGeometry& g, double release_m,
                                             const PalmState* start = nullptr,
                                             double tolerance = 1e-10);

}  // namespace foldhand::model::inline palm
