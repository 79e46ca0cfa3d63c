#pragma once
// The palm fold table: palm-servo angle → quasi-static frame angles, from the equilibrium solved in
// palm_equilibrium.hpp. Used by `foldhand palm`, the firmware header and the folding workspace.
#include <vector>

#include "model/hand/hand.hpp"

namespace foldhand::model::inline palm {

struct PalmTableRow {
  double servo_angle_rad = 0;            // 0 = tendons fully wound (palm adducted)
  double tendon_release_m = 0;           // pulley radius × servo angle
  std::vector<double> frame_angles_rad;  // φ per palm frame, in Hand::palm.frames order
  std::vector<double> tendon_tension_n;  // per palm tendon, in Hand::palm.tendons order
  double servo_torque_nm = 0;            // pulley radius × Σ tensions
};

struct PalmTable {
  std::vector<PalmTableRow> rows;  // servo angle ascending, first row 0, last row the full travel
  double full_release_m = 0;       // tendon release at which every frame reaches its abduction stop
};

// Solves the equilibrium at `n_rows` servo angles evenly spaced from 0 to the servo angle that
// releases the palm fully (clamped to the palm servo's travel). Throws std::runtime_error if the
// solver fails at any row, and foldhand::InputError (a std::runtime_error) for a palm that does
// not fold (model/palm/palm_folds.hpp: a fixed palm has no fold table).
PalmTable palm_fold_table(const Hand& hand, int n_rows);

}  // namespace foldhand::model::inline palm
