#pragma once
// Frame angles for any palm-servo angle, by linear interpolation in a fold table whose rows are
// evenly spaced in servo angle (palm_fold_table): O(1) per query, for the Monte Carlo hot loop.
// The interpolation error is second order in the row spacing; with the default 65 rows over the
// travel it is below 0.01° on the default hand (tests/model/workspace_test.cpp).
#include <vector>

#include "model/palm/palm_table.hpp"

namespace foldhand::model::inline palm {

class PalmInterpolator {
 public:
  explicit PalmInterpolator(const PalmTable& table);

  double max_servo_angle() const { return max_angle_; }
  // Abduction of frame `frame` at servo angle `a` (clamped to the table's range).
  double frame_angle(int frame, double a) const;

 private:
  int rows_ = 0, frames_ = 0;
  double max_angle_ = 0;
  std::vector<double> angles_;  // rows × frames, row-major
};

}  // namespace foldhand::model::inline palm
