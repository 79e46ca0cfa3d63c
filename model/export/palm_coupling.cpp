#include "model/export/palm_coupling.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "model/palm/servo_map.hpp"

namespace foldhand::model::exporting {

PalmCoupling fit_palm_coupling(const Hand& hand, int rows) {
  return fit_palm_coupling(hand, palm_fold_table(hand, rows));
}

PalmCoupling fit_palm_coupling(const Hand& hand, const PalmTable& table) {
  PalmCoupling c;
  c.servo = hand.palm.servo;
  c.servo_max_rad = table.rows.back().servo_angle_rad;
  if (const int si = hand.servo_index(hand.palm.servo); si >= 0) {
    const ServoMap map(hand.servos[static_cast<size_t>(si)]);
    c.pulses_known = true;
    c.pulse_wound_us = map.pulse_at_release_us(0.0);
    c.pulse_at_max_us = map.pulse_at_release_us(c.servo_max_rad);
  }
  const int n = static_cast<int>(table.rows.size());
  // In the scaled angle u = s / s_max the quartic through both end rows exactly (so the frames
  // rest on the table's adducted and abducted angles, not a little past a stop) is
  //   φ(u) = φ0 + (φ1 − φ0) u + u (1 − u) (c0 + c1 u + c2 u²),
  // c fitted by least squares to the other rows; one QR of the basis serves every frame.
  Eigen::VectorXd u(n);
  for (int i = 0; i < n; ++i)
    u(i) = c.servo_max_rad > 0
               ? table.rows[static_cast<size_t>(i)].servo_angle_rad / c.servo_max_rad
               : 0;
  Eigen::MatrixXd basis(n, 3);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) basis(i, k) = u(i) * (1 - u(i)) * std::pow(u(i), k);
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(basis);
  for (size_t f = 0; f < hand.palm.frames.size(); ++f) {
    if (hand.palm.frames[f].side == 0) continue;
    Eigen::VectorXd phi(n);
    for (int i = 0; i < n; ++i) phi(i) = table.rows[static_cast<size_t>(i)].frame_angles_rad[f];
    const double p0 = phi(0), p1 = phi(n - 1);
    const Eigen::VectorXd rest = phi - (Eigen::VectorXd::Constant(n, p0) + (p1 - p0) * u);
    const Eigen::Vector3d cc = n > 3 ? Eigen::Vector3d(qr.solve(rest)) : Eigen::Vector3d::Zero();
    // Monomials in u: φ0, (φ1 − φ0) + c0, c1 − c0, c2 − c1, −c2; then u = s / s_max.
    const std::array<double, 5> in_u = {p0, p1 - p0 + cc(0), cc(1) - cc(0), cc(2) - cc(1), -cc(2)};
    FrameCoupling fc;
    fc.joint = hand.palm.frames[f].name + "_abduction";
    for (size_t k = 0; k < 5; ++k)
      fc.coef[k] = c.servo_max_rad > 0 ? in_u[k] / std::pow(c.servo_max_rad, double(k))
                                       : (k == 0 ? p0 : 0.0);
    double err = 0;
    for (int i = 0; i < n; ++i) {
      double v = 0;
      for (size_t k = 5; k-- > 0;) v = v * u(i) + in_u[k];
      err = std::max(err, std::abs(v - phi(i)));
    }
    fc.fit_error_rad = err;
    c.frames.push_back(fc);
  }
  return c;
}

}  // namespace foldhand::model::exporting
