#pragma once
// A small dense solver for the palm equilibrium (palm_equilibrium.hpp), replacing Ipopt in the
// hot path (issue 18, aim 3). The problem has at most 8 moving frames and a handful of tendons,
// is smooth, and its energy is quadratic:
//   min_φ  E(φ) = Σ ½ k (u − (φ_outer − φ_inner))²
//   s.t.   L_t(φ) ≤ B_t = L_t(closed) + s,   φ_min ≤ φ ≤ φ_max.
// Sequential quadratic programming with the exact Hessian of the Lagrangian: each step solves the
// convex QP
//   min_d ½ dᵀ W d + ∇Eᵀ d   s.t.  L_t + ∇L_tᵀ d ≤ B_t,  φ_min ≤ φ + d ≤ φ_max,
//   W = ∇²E + Σ_t λ_t ∇²L_t
// by the Goldfarb–Idnani dual active-set method (no feasible start needed, exact active set at
// the end, degenerate active sets such as the closed palm — tendon and every stop at once —
// handled by its drop steps), with an ℓ1 merit line search. Near the solution the steps are full
// and convergence is quadratic, so the result is the KKT point to rounding (Ipopt's interior point
// stops at its tolerance, a few 1e-9 rad off a stop). ∇E and ∇L_t come from ceres::Jet through
// the same templated geometry as everything else (palm_geometry.hpp); ∇²E is the constant spring
// matrix and ∇²L_t the closed form of a chord between two circles (below), both checked against
// differences of the Jet gradients in tests/model/palm_solver_test.cpp.
#include <Eigen/Core>
#include <vector>

#include "model/palm/palm_geometry.hpp"

namespace foldhand::model::inline palm {

inline constexpr int kPalmSolverMaxFrames = 8;   // moving frames
inline constexpr int kPalmSolverMaxTendons = 8;  // palm tendons
inline constexpr int kPalmSolverMaxRows = kPalmSolverMaxTendons + 2 * kPalmSolverMaxFrames;

// Fixed-capacity dense types: no heap allocation inside the solve.
using PalmMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                              kPalmSolverMaxFrames, kPalmSolverMaxFrames>;
using PalmVec = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kPalmSolverMaxFrames, 1>;
using QpConstraints = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                                    kPalmSolverMaxFrames, kPalmSolverMaxRows>;
using QpRowVec = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kPalmSolverMaxRows, 1>;

struct PalmSqpResult {
  bool converged = false;
  std::vector<double> x;       // moving frames' angles, in PalmGeometry::moving order
  std::vector<double> lambda;  // tendon multipliers (N): the tensions where a route frame is free
  int iterations = 0;
};

// Solves the equilibrium for the tendon budgets `budget` (L_t(closed) + s, one per tendon) from
// `x0` (moving frames, clamped into the stops). Not converged (the caller falls back to Ipopt)
// when the problem exceeds the fixed sizes above, a QP is infeasible, or 100 iterations pass.
PalmSqpResult solve_palm_sqp(const PalmGeometry& g, const std::vector<double>& budget,
                             const std::vector<double>& x0);

// ∇²L_t with respect to the moving frames (n × n, n = g.moving.size() ≤ kPalmSolverMaxFrames), at
// frame angles `phi` (one per frame). Each segment is a chord Δ = h_b(φ_b) − h_a(φ_a) of length ℓ =
// |Δ|, u = Δ/ℓ:
//   ∂²ℓ/∂φ_b² = h_b'ᵀ(I − uuᵀ)h_b'/ℓ + uᵀh_b'',  ∂²ℓ/∂φ_a² = h_a'ᵀ(I − uuᵀ)h_a'/ℓ − uᵀh_a'',
//   ∂²ℓ/∂φ_a∂φ_b = −h_aᵀ'(I − uuᵀ)h_b'/ℓ,
// with h' = side·l1·(cos σ, −sin σ, 0) and h'' = −l1·(sin σ, cos σ, 0) for σ = side·(ψ + φ).
PalmMat tendon_length_hessian(const PalmGeometry& g, int t, const double* phi);

// ∇²E with respect to the moving frames: Σ k (e_o − e_i)(e_o − e_i)ᵀ.
PalmMat palm_energy_hessian(const PalmGeometry& g);

// Dense strictly convex QP  min ½ xᵀGx + aᵀx  s.t.  C.col(i)ᵀ x ≥ b(i)  (Goldfarb & Idnani 1983,
// the dual method with the inverse Hessian formed explicitly: n ≤ 8, so recomputing the projected
// quantities at every step costs less than maintaining factorisations). Returns false when G is
// not positive definite or the constraints are infeasible; `u` holds every constraint's
// multiplier (0 when inactive): G x + a = C u, u ≥ 0, uᵢ (Cᵢᵀx − bᵢ) = 0.
bool solve_dense_qp(const PalmMat& G, const PalmVec& a, const QpConstraints& C, const QpRowVec& b,
                    PalmVec& x, QpRowVec& u);

}  // namespace foldhand::model::inline palm
