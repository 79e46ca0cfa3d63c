#include "model/statics/paper_eq4.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "model/statics/dorsal_spring.hpp"

namespace foldhand::model::inline statics {
namespace {

using V2 = Eigen::Vector2d;  // (y, z) in the flexion plane

// Rotation by Θ in the flexion plane (flexion turns y towards z, as rot_x in the kinematics).
V2 rot(double a, const V2& v) {
  const double c = std::cos(a), s = std::sin(a);
  return V2(c * v.x() - s * v.y(), s * v.x() + c * v.y());
}
// Planar moment of force f at lever r, positive in flexion (y → z).
double cross2(const V2& r, const V2& f) {
  return r.x() * f.y() - r.y() * f.x();
}
double angle_to(const V2& normal, const V2& dir) {
  return std::acos(std::clamp(normal.dot(dir), -1.0, 1.0));
}

// A force and its point of application.
struct Applied {
  V2 point = V2::Zero(), force = V2::Zero();
};

}  // namespace

double paper_eq4_row(int n, int n_i, double t, double spring_n, double spring_next,
                     const Eq4Row& th) {
  if (n == n_i) return t * std::cos(th.tendon_in) + spring_n * std::cos(th.spring_in);
  return t * (std::cos(th.tendon_in) - std::cos(th.tendon_out)) +
         spring_n * std::cos(th.spring_in) - spring_next * std::cos(th.spring_out);
}

PaperEq4 paper_eq4(const Finger& finger, const double* gamma, double t, const Eq4Routing& routing) {
  PaperEq4 out;
  const int n = static_cast<int>(finger.phalanges.size());
  if (n < 1 || n > kMaxPhalanges) throw std::invalid_argument("paper_eq4: 1 … 4 phalanges");
  out.n = n;
  const auto& ph = finger.phalanges;
  // Joint positions and phalanx orientations (Θ_0 = 0: the finger base frame).
  std::array<double, kMaxPhalanges + 1> theta{};  // theta[k] = Θ_k, theta[0] = 0
  out.joint[0] = V2::Zero();
  for (int k = 0; k < n; ++k) {
    theta[k + 1] = theta[k] + gamma[k];
    out.orientation[k] = theta[k + 1];
    out.joint[k + 1] = out.joint[k] + rot(theta[k + 1], V2(ph[k].length_m, 0));
  }
  auto r = [&](int k) { return ph[k].tendon_moment_arm_m; };
  auto s = [&](int k) { return routing.hole_setback_ratio * ph[k].tendon_moment_arm_m; };

  // Tendon: u[k] is line 2k+1 (0-based k: the segment across joint k+1), pointing proximally,
  // from the proximal hole of phalanx k to the distal hole of phalanx k−1 (or the base hole).
  std::array<V2, kMaxPhalanges> hole_p{}, hole_d_prev{}, u{};
  for (int k = 0; k < n; ++k) {
    hole_p[k] = out.joint[k] + rot(theta[k + 1], V2(s(k), r(k)));
    hole_d_prev[k] = out.joint[k] + rot(theta[k], V2(-s(k), r(k)));
    u[k] = (hole_d_prev[k] - hole_p[k]).normalized();
    out.moment_arm[k] = cross2(hole_p[k] - out.joint[k], u[k]);
    out.holes_clear = out.holes_clear && out.moment_arm[k] > 0;
  }

  // Dorsal springs: v[k] at the distal anchor (on phalanx k), w[k] at the proximal anchor (on
  // phalanx k−1), bearing resultant through joint k.
  std::array<V2, kMaxPhalanges> anchor_d{}, anchor_p{}, v{}, w{};
  for (int k = 0; k < n; ++k) {
    const DorsalSpring& sp = ph[k].dorsal;
    v[k] = w[k] = out.bearing_force[k] = V2::Zero();
    anchor_d[k] = anchor_p[k] = out.joint[k];
    if (!(sp.rate_n_per_m > 0) || !(sp.anchor_proximal_m > sp.bearing_radius_m) ||
        !(sp.anchor_distal_m > sp.bearing_radius_m))
      continue;  // no spring: T_k = 0
    const double half = 0.5 * sp.alpha0_rad;
    anchor_p[k] =
        out.joint[k] + rot(theta[k], V2(-std::sin(half), -std::cos(half)) * sp.anchor_proximal_m);
    anchor_d[k] =
        out.joint[k] + rot(theta[k + 1], V2(std::sin(half), -std::cos(half)) * sp.anchor_distal_m);
    out.spring_tension[k] = dorsal_spring_tension(sp, gamma[k]);
    if (gamma[k] <= dorsal_contact_angle(sp)) {
      v[k] = (anchor_p[k] - anchor_d[k]).normalized();
      w[k] = -v[k];
    } else {
      // Each end leaves along its tangent to the bearing; the tangent point is acos(r1/l) from
      // the anchor, on the dorsal arc between the anchors (decreasing angle from the distal one).
      const double rb = sp.bearing_radius_m;
      const V2 dd = anchor_d[k] - out.joint[k], dp = anchor_p[k] - out.joint[k];
      const double ad = std::atan2(dd.y(), dd.x()) - std::acos(rb / sp.anchor_distal_m);
      const double ap = std::atan2(dp.y(), dp.x()) + std::acos(rb / sp.anchor_proximal_m);
      const V2 qd = out.joint[k] + rb * V2(std::cos(ad), std::sin(ad));
      const V2 qp = out.joint[k] + rb * V2(std::cos(ap), std::sin(ap));
      v[k] = (qd - anchor_d[k]).normalized();
      w[k] = (qp - anchor_p[k]).normalized();
      out.bearing_force[k] = -out.spring_tension[k] * (v[k] + w[k]);
    }
  }

  // Rows of Eq. 4 and the forces behind them, phalanx by phalanx.
  std::array<std::array<Applied, 4>, kMaxPhalanges> applied{};
  for (int k = 0; k < n; ++k) {
    const V2 z = rot(theta[k + 1], V2(0, 1));
    Eq4Row& row = out.theta[k];
    const bool last = k == n - 1;
    row.tendon_in = angle_to(z, u[k]);
    row.spring_in = angle_to(z, v[k]);
    applied[k][0] = {hole_p[k], t * u[k]};
    applied[k][1] = {anchor_d[k], out.spring_tension[k] * v[k]};
    if (!last) {
      row.tendon_out = angle_to(z, u[k + 1]);
      row.spring_out = angle_to(z, -w[k + 1]);
      applied[k][2] = {hole_d_prev[k + 1], -t * u[k + 1]};
      applied[k][3] = {anchor_p[k + 1], out.spring_tension[k + 1] * w[k + 1]};
    }
    out.force[k] = paper_eq4_row(k + 1, n, t, out.spring_tension[k],
                                 last ? 0.0 : out.spring_tension[k + 1], row);
    out.net_force[k] = V2::Zero();
    out.own_moment[k] = 0;
    for (const Applied& a : applied[k]) {
      out.net_force[k] += a.force;
      out.own_moment[k] += cross2(a.point - out.joint[k], a.force);
    }
  }
  for (int j = 0; j < n; ++j) {
    double m = 0;
    for (int k = j; k < n; ++k) {
      for (const Applied& a : applied[k]) m += cross2(a.point - out.joint[j], a.force);
      if (k > j) m += cross2(out.joint[k] - out.joint[j], out.bearing_force[k]);
    }
    out.subchain_moment[j] = m;
  }
  return out;
}

}  // namespace foldhand::model::inline statics
