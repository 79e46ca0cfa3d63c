#include "model/palm/palm_table.hpp"

#include <algorithm>
#include <stdexcept>

#include "model/io/input_error.hpp"
#include "model/palm/palm_equilibrium.hpp"
#include "model/palm/palm_folds.hpp"
#include "model/palm/servo_map.hpp"

namespace foldhand::model::inline palm {

PalmTable palm_fold_table(const Hand& hand, int n_rows) {
  if (n_rows < 2) throw std::invalid_argument("palm table: at least 2 rows");
  // A fixed palm has one posture and no servo to index rows by: refuse with the reason rather
  // than return rows the interpolators and the header would divide by (callers that can do
  // without the table ask palm_folds() first).
  if (const std::string why = palm_fold_refusal(hand); !why.empty()) throw InputError(why);
  const PalmGeometry g = make_palm_geometry(hand);
  if (g.pulley_radius <= 0) throw std::invalid_argument("palm table: pulley radius must be > 0");
  PalmTable table;
  table.full_release_m = full_release(g);
  double max_angle = table.full_release_m / g.pulley_radius;
  if (g.servo_travel > 0) max_angle = std::min(max_angle, g.servo_travel);
  PalmState warm = closed_palm(g);
  for (int i = 0; i < n_rows; ++i) {
    PalmTableRow row;
    row.servo_angle_rad = max_angle * i / (n_rows - 1);
    row.tendon_release_m = pulley_tendon_m(row.servo_angle_rad, g.pulley_radius);
    // Continuation: each row starts from the previous equilibrium.
    const PalmEquilibrium eq = solve_palm_equilibrium(g, row.tendon_release_m, &warm);
    warm = eq.state;
    row.frame_angles_rad = eq.state.frame_angles;
    row.tendon_tension_n = eq.tendon_tension_n;
    row.servo_torque_nm = eq.servo_torque_nm;
    table.rows.push_back(std::move(row));
  }
  return table;
}

}  // namespace foldhand::model::inline palm
