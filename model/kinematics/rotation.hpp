#pragma once
// Rotation helpers templated on the scalar (double or ceres::Jet). Angles in rad.
#include <Eigen/Core>
#include <cmath>

namespace foldhand::model::inline kinematics {

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Mat3 = Eigen::Matrix<T, 3, 3>;

template <typename T>
Mat3<T> rot_x(const T& a) {
  using std::cos;
  using std::sin;
  const T c = cos(a), s = sin(a);
  Mat3<T> r;
  r << T(1), T(0), T(0), T(0), c, -s, T(0), s, c;
  return r;
}

template <typename T>
Mat3<T> rot_y(const T& a) {
  using std::cos;
  using std::sin;
  const T c = cos(a), s = sin(a);
  Mat3<T> r;
  r << c, T(0), s, T(0), T(1), T(0), -s, T(0), c;
  return r;
}

// Rz from the angle's cosine c and sine s.
template <typename T>
Mat3<T> rot_z_cs(const T& c, const T& s) {
  Mat3<T> r;
  r << c, -s, T(0), s, c, T(0), T(0), T(0), T(1);
  return r;
}

template <typename T>
Mat3<T> rot_z(const T& a) {
  using std::cos;
  using std::sin;
  return rot_z_cs<T>(cos(a), sin(a));
}

// Rodrigues' formula about a constant unit axis, R = I + sin(a)·K + (1 − cos(a))·K², from the
// angle's cosine c and sine s.
template <typename T>
Mat3<T> rot_axis_cs(const Eigen::Vector3d& axis, const T& c, const T& s) {
  Eigen::Matrix3d k;
  k << 0, -axis.z(), axis.y(), axis.z(), 0, -axis.x(), -axis.y(), axis.x(), 0;
  // K² entry by entry: the sums K·K forms, less its products with K's zero diagonal (which add
  // exact zeros), so the same doubles at a fifth of the operations (this runs every posture).
  const double x = axis.x(), y = axis.y(), z = axis.z();
  Eigen::Matrix3d k2;
  k2 << -(z * z) + -(y * y), y * x, z * x,  //
      x * y, -(z * z) + -(x * x), z * y,    //
      x * z, y * z, -(y * y) + -(x * x);
  const T c1 = T(1) - c;
  Mat3<T> r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = T(i == j ? 1.0 : 0.0) + s * k(i, j) + c1 * k2(i, j);
  return r;
}

template <typename T>
Mat3<T> rot_axis(const Eigen::Vector3d& axis, const T& a) {
  using std::cos;
  using std::sin;
  return rot_axis_cs<T>(axis, cos(a), sin(a));
}

// R = Rz(yaw)·Ry(pitch)·Rx(roll), the hand file's `rpy_deg` convention.
inline Eigen::Matrix3d rot_rpy(const Eigen::Vector3d& rpy) {
  return rot_z(rpy.z()) * rot_y(rpy.y()) * rot_x(rpy.x());
}

}  // namespace foldhand::model::inline kinematics
