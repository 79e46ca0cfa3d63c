#pragma once
// Where an in-hand rotation turns the object about: the fixed point of its planar rigid motion.
//
// Table III reports a rotation α about z and a translation t of the object's centre. In the palm
// plane a rigid motion that turns by α ≠ 0 is a rotation by α about one point P (Chasles), and
// the centre moves by |t_xy| = 2 |c₀ − P| sin(|α| / 2). So a rotation and a translation name the
// distance of P from the object's centre: the paper's figures (25.1° with 5.66 mm for the 65 mm
// pepper) put P ≈ 13 mm from it, a turn about the object itself; a sphere carried by the fan
// turns about the fan's axis (model/inhand/README.md, "Why the grasp is lost"), ≈ 100 mm away.
// The simulation's P against the axis is the mechanism's figure, whether or not a run completes.
#include <Eigen/Core>

#include <cmath>

namespace foldhand::model::inhand {

struct PlanarRotationCentre {
  bool defined = false;  // false when |α| is too small for a centre to be meaningful
  Eigen::Vector2d point_m = Eigen::Vector2d::Zero();  // P in the palm frame's x, y
  double from_object_m = 0;    // |c₀ − P|: the turn's radius about the object's start centre
  double from_fan_axis_m = 0;  // |P|: the palm frame's z axis is the fan's base axis
};

// Below this turn (0.1°) the centre is ill-conditioned: a 0.1 mm jitter of the sphere's centre
// would move P by ≈ 60 mm.
inline constexpr double kMinRotationForCentreRad = 0.1 * M_PI / 180;

// P from the object's centre before (c0) and after (c1) a turn by alpha about +z: c₁ = P + R(α)
// (c₀ − P), so (I − R(α)) P = c₁ − R(α) c₀. The out-of-plane components are ignored.
inline PlanarRotationCentre planar_rotation_centre(const Eigen::Vector3d& c0,
                                                   const Eigen::Vector3d& c1, double alpha) {
  PlanarRotationCentre out;
  if (!(std::abs(alpha) >= kMinRotationForCentreRad)) return out;
  const double c = std::cos(alpha), s = std::sin(alpha);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  const Eigen::Vector2d a = c0.head<2>(), b = c1.head<2>();
  // I − R(α) = [[1 − c, s], [−s, 1 − c]], determinant 2(1 − c) > 0 for α ≠ 0.
  Eigen::Matrix2d inv;
  inv << 1 - c, -s, s, 1 - c;
  out.point_m = inv * (b - r * a) / (2 * (1 - c));
  out.from_object_m = (a - out.point_m).norm();
  out.from_fan_axis_m = out.point_m.norm();
  out.defined = true;
  return out;
}

// The distance of P from the object's centre that a rotation α and a planar translation t imply:
// t / (2 sin(|α| / 2)). For published figures, which give magnitudes only.
inline double rotation_radius_m(double alpha, double translation_m) {
  return translation_m / (2 * std::sin(0.5 * std::abs(alpha)));
}

}  // namespace foldhand::model::inhand
