#include "model/export/palm_coupling.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "model/palm/palm_table.hpp"

namespace foldhand::model::exporting {

PalmCoupling fit_palm_coupling(const Hand& hand, int rows) {
  const PalmTable table = palm_fold_table(hand, rows);
  PalmCoupling c;
  c.servo = hand.palm.servo;
  c.servo_max_rad = table.rows.back().servo_angle_rad;
  const int n = static_cast<int>(table.rows.size());
  // Least squares in the scaled angle u = s / s_max (well conditioned), then back to s.
  Eigen::MatrixXd a(n, 5);
  for (int i = 0; i < n; ++i) {
    const double u = c.servo_max_rad > 0
                         ? table.rows[static_cast<size_t>(i)].servo_angle_rad / c.servo_max_rad
                         : 0;
    for (int k = 0; k < 5; ++k) a(i, k) = std::pow(u, k);
  }
  for (size_t f = 0; f < hand.palm.frames.size(); ++f) {
    if (hand.palm.frames[f].side == 0) continue;
    Eigen::VectorXd phi(n);
    for (int i = 0; i < n; ++i) phi(i) = table.rows[static_cast<size_t>(i)].frame_angles_rad[f];
    const Eigen::VectorXd b = a.colPivHouseholderQr().solve(phi);
    FrameCoupling fc;
    fc.joint = hand.palm.frames[f].name + "_abduction";
    for (int k = 0; k < 5; ++k)
      fc.coef[static_cast<size_t>(k)] =
          c.servo_max_rad > 0 ? b(k) / std::pow(c.servo_max_rad, k) : (k == 0 ? b(0) : 0.0);
    fc.fit_error_rad = (a * b - phi).cwiseAbs().maxCoeff();
    c.frames.push_back(fc);
  }
  return c;
}

}  // namespace foldhand::model::exporting
