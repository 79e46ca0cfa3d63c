#pragma once
// Shared by the palm solver tests: the dense SQP (model/palm/palm_solver.hpp) against Ipopt
// (solve_palm_equilibrium_ipopt) on a hand, row by row along its fold table.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "model/palm/palm_equilibrium.hpp"
#include "model/palm/palm_table.hpp"

namespace foldhand::testing {

// Ipopt to 1e-14 is the oracle: at its default 1e-10 the interior point stops up to 1.4e-8 rad
// short of a stop (README "Palm mechanism"; the 1e-10 comparison is palm_solver_test's
// IpoptAtItsOldToleranceIsWithinItsOwnError).
inline constexpr double kOracleTolerance = 1e-14;
// Frame angles: the bound. Tensions: a free frame's tension is −(∂E/∂φ)/(∂L/∂φ), so an
// angle error ε moves it by ~k·ε/(∂L/∂φ) ≈ 0.08·1e-9/5e-3 ≈ 2e-8 N; 1e-7 N leaves room.
inline constexpr double kAngleTol = 1e-9;
inline constexpr double kTensionTol = 1e-7;

// The fold table of `hand` by Ipopt alone, exactly as palm_fold_table builds it (rows evenly
// spaced in servo angle up to the full release, each warm-started from the previous row).
inline model::PalmTable ipopt_fold_table(const model::Hand& hand, int n_rows,
                                         double tolerance = kOracleTolerance) {
  const model::PalmTable dense = model::palm_fold_table(hand, n_rows);  // the same row grid
  const model::PalmGeometry g = model::make_palm_geometry(hand);
  model::PalmTable t = dense;
  model::PalmState warm = model::closed_palm(g);
  for (auto& row : t.rows) {
    const model::PalmEquilibrium eq =
        model::solve_palm_equilibrium_ipopt(g, row.tendon_release_m, &warm, tolerance);
    warm = eq.state;
    row.frame_angles_rad = eq.state.frame_angles;
    row.tendon_tension_n = eq.tendon_tension_n;
    row.servo_torque_nm = eq.servo_torque_nm;
  }
  return t;
}

// Every row: the dense solver itself produced it (no Ipopt fallback) and it equals Ipopt's from
// the same start (the previous row's equilibrium); every fourth row also cold (mid-travel).
inline void expect_dense_matches_ipopt(const model::Hand& hand, const std::string& label,
                                       int n_rows = 65) {
  const model::PalmGeometry g = model::make_palm_geometry(hand);
  const model::PalmTable table = model::palm_fold_table(hand, n_rows);
  const model::PalmTable oracle = ipopt_fold_table(hand, n_rows);
  ASSERT_EQ(table.rows.size(), oracle.rows.size());
  model::PalmState warm = model::closed_palm(g);
  for (size_t r = 0; r < table.rows.size(); ++r) {
    const auto& row = table.rows[r];
    const double s = row.tendon_release_m;
    const model::PalmEquilibrium warm_eq = model::solve_palm_equilibrium(g, s, &warm);
    warm = warm_eq.state;
    EXPECT_EQ(warm_eq.solver, model::PalmSolver::kDenseSqp) << label << " row " << r;
    const bool cold = r % 4 == 0;
    const model::PalmEquilibrium cold_eq = cold ? model::solve_palm_equilibrium(g, s) : warm_eq;
    const model::PalmEquilibrium cold_ipopt =
        cold ? model::solve_palm_equilibrium_ipopt(g, s, nullptr, kOracleTolerance) : warm_eq;
    EXPECT_EQ(cold_eq.solver, model::PalmSolver::kDenseSqp) << label << " row " << r;
    for (size_t j = 0; j < g.frames.size(); ++j) {
      const double want = oracle.rows[r].frame_angles_rad[j];
      EXPECT_NEAR(row.frame_angles_rad[j], want, kAngleTol)
          << label << " table row " << r << " frame " << g.frames[j].name;
      EXPECT_NEAR(warm_eq.state.frame_angles[j], want, kAngleTol)
          << label << " warm row " << r << " frame " << g.frames[j].name;
      EXPECT_NEAR(cold_eq.state.frame_angles[j], cold_ipopt.state.frame_angles[j], kAngleTol)
          << label << " cold row " << r << " frame " << g.frames[j].name;
    }
    for (size_t t = 0; t < g.tendons.size(); ++t) {
      EXPECT_NEAR(row.tendon_tension_n[t], oracle.rows[r].tendon_tension_n[t], kTensionTol)
          << label << " row " << r << " tendon " << g.tendons[t].name;
      EXPECT_NEAR(cold_eq.tendon_tension_n[t], cold_ipopt.tendon_tension_n[t], kTensionTol)
          << label << " cold row " << r << " tendon " << g.tendons[t].name;
    }
    EXPECT_NEAR(row.servo_torque_nm, oracle.rows[r].servo_torque_nm,
                g.pulley_radius * kTensionTol * static_cast<double>(g.tendons.size()))
        << label << " row " << r;
  }
}

}  // namespace foldhand::testing
