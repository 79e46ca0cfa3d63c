#pragma once
// Forward kinematics of one finger chain on the fan palm (Eq. 1: T_{i,k} = ^{b_h}T · ^{k}T),
// written once and templated on the scalar so it runs in double and in ceres::Jet.
// Joint vector q = [φ, β, θ_1 … θ_n] (FingerChain::dofs()).
#include <Eigen/Geometry>
#include <array>
#include <cmath>

#include "model/kinematics/finger_chain.hpp"
#include "model/kinematics/rotation.hpp"

namespace foldhand::model::inline kinematics {

// Everything a grasp analysis needs of one finger posture, in the palm base frame b_h.
template <typename T>
struct FingerPose {
  int n = 0;
  std::array<Vec3<T>, kMaxPhalanges> joint;  // origin of flexion joint k (proximal end)
  std::array<Mat3<T>, kMaxPhalanges>
      rotation;  // phalanx k: columns x (joint axis), y (along), z (palmar)
  std::array<Vec3<T>, kMaxPhalanges> contact;         // contact candidate on the palmar face
  std::array<Vec3<T>, kMaxPhalanges> contact_normal;  // unit outward palmar normal there
  Vec3<T> tip;                                        // distal end of the last phalanx, on its axis
  Vec3<T> base_axis;  // the compliant base's axis in b_h (its origin is joint[0])
};

namespace detail {
// Rotation by Rz(−side·φ) applied to a vector: abduction moves a frame away from the middle.
template <typename T>
Vec3<T> palm_rotate(int side, const T& phi, const Vec3<T>& v) {
  using std::cos;
  using std::sin;
  if (side == 0) return v;
  const T a = T(double(side)) * phi;
  const T c = cos(a), s = sin(a);
  return Vec3<T>(c * v.x() + s * v.y(), -s * v.x() + c * v.y(), v.z());
}

// Rodrigues on a vector: v cosβ + (k × v) sinβ + k (k·v)(1 − cosβ).
template <typename T>
Vec3<T> axis_rotate(const Eigen::Vector3d& k, const T& c, const T& s, const Vec3<T>& v) {
  const Vec3<T> kt = k.cast<T>();
  return v * c + kt.cross(v) * s + kt * (kt.dot(v) * (T(1) - c));
}
}  // namespace detail

// The angles whose cosine and sine a pose needs, slot by slot: the palm rotation −side·φ (slot 0,
// 0 when side == 0: no rotation), the base β (slot 1) and the cumulative flexion θ_1 + … + θ_k of
// phalanx k (slot 2 + k). finger_pose computes them itself; a caller posing many postures can
// take their cosines and sines in one batch (model/workspace/sincos_batch.hpp).
inline constexpr int kPoseAngles = kMaxPhalanges + 2;

template <typename T>
void finger_pose_angles(const FingerChain& chain, const T* q, T* angle) {
  angle[0] = chain.side == 0 ? T(0) : T(-double(chain.side)) * q[0];
  angle[1] = q[1];
  T theta = T(0);
  for (int k = 0; k < chain.n; ++k) {
    theta = theta + q[2 + k];
    angle[2 + k] = theta;
  }
}

namespace detail {
// Full pose from the cosines c[slot] and sines s[slot] of finger_pose_angles, written into `out`
// (slots k < chain.n and the rest; those past n are left as they are).
template <typename T>
void finger_pose_cs(const FingerChain& chain, const T* c, const T* s, FingerPose<T>& out) {
  out.n = chain.n;
  // palm = Rz(φ) (the identity for the middle frame) applied to the mount without multiplying
  // out Rz's zeros and ones: the same sums the 3×3 products form, less exact zeros.
  const Mat3<T> mount = chain.mount_rotation.cast<T>();
  const Vec3<T> mount_at = chain.mount_position.cast<T>();
  Mat3<T> palm_mount = mount;
  Vec3<T> origin = mount_at;
  if (chain.side != 0) {
    const T& c0 = c[0];
    const T& s0 = s[0];
    palm_mount.row(0) = c0 * mount.row(0) + (-s0) * mount.row(1);
    palm_mount.row(1) = s0 * mount.row(0) + c0 * mount.row(1);
    origin.x() = c0 * mount_at.x() + (-s0) * mount_at.y();
    origin.y() = s0 * mount_at.x() + c0 * mount_at.y();
  }
  const Mat3<T> base = palm_mount * rot_axis_cs<T>(chain.base_axis, c[1], s[1]);
  out.base_axis = palm_mount * chain.base_axis.cast<T>();  // Rodrigues leaves its axis fixed
  Vec3<T> joint = origin;
  for (int k = 0; k < chain.n; ++k) {
    // base · Rx(θ) with Rx's zeros and ones not multiplied out: the same sums the 3×3 product
    // forms, less the terms that are exactly 0 (this runs for every finger of every posture).
    const T& ck = c[2 + k];
    const T& sk = s[2 + k];
    Mat3<T>& r = out.rotation[k];
    r.col(0) = base.col(0);
    r.col(1) = base.col(1) * ck + base.col(2) * sk;
    r.col(2) = base.col(1) * (-sk) + base.col(2) * ck;
    const Vec3<T> along = r.col(1);
    const Vec3<T> palmar = r.col(2);
    out.joint[k] = joint;
    out.contact[k] = joint + along * T(chain.contact_at[k] * chain.length[k]) +
                     palmar * T(0.5 * chain.thickness[k]);
    out.contact_normal[k] = palmar;
    joint = joint + along * T(chain.length[k]);
  }
  out.tip = joint;
}

template <typename T>
FingerPose<T> finger_pose_cs(const FingerChain& chain, const T* c, const T* s) {
  FingerPose<T> out;
  finger_pose_cs(chain, c, s, out);
  return out;
}
}  // namespace detail

// Full pose: joint origins, phalanx orientations, contact candidates with normals, fingertip.
template <typename T>
FingerPose<T> finger_pose(const FingerChain& chain, const T* q) {
  using std::cos;
  using std::sin;
  std::array<T, kPoseAngles> a, c, s;
  finger_pose_angles(chain, q, a.data());
  for (int i = 0; i < chain.n + 2; ++i) {
    c[static_cast<size_t>(i)] = cos(a[static_cast<size_t>(i)]);
    s[static_cast<size_t>(i)] = sin(a[static_cast<size_t>(i)]);
  }
  return detail::finger_pose_cs(chain, c.data(), s.data());
}

// finger_pose(chain, q) from the cosines and sines of finger_pose_angles(chain, q), slots
// 0 … n + 1 (computed elsewhere, e.g. many postures' at once).
inline FingerPose<double> finger_pose_from_trig(const FingerChain& chain, const double* cos_angle,
                                                const double* sin_angle) {
  return detail::finger_pose_cs(chain, cos_angle, sin_angle);
}

// The same into an existing pose (a hot loop's scratch: no 600-byte copy per posture). Slots past
// chain.n are left as they are, so keep one pose per chain.
inline void finger_pose_from_trig(const FingerChain& chain, const double* cos_angle,
                                  const double* sin_angle, FingerPose<double>& out) {
  detail::finger_pose_cs(chain, cos_angle, sin_angle, out);
}

// Fingertip only: the hot path of the Monte Carlo workspace. Flexion is planar in the finger base
// frame, so the chain reduces to n cumulative-angle sin/cos pairs, one Rodrigues rotation and one
// rotation about z.
template <typename T>
Vec3<T> fingertip_position(const FingerChain& chain, const T* q) {
  using std::cos;
  using std::sin;
  T y = T(0), z = T(0), theta = T(0);
  for (int k = 0; k < chain.n; ++k) {
    theta = theta + q[2 + k];
    y = y + T(chain.length[k]) * cos(theta);
    z = z + T(chain.length[k]) * sin(theta);
  }
  const Vec3<T> pf(T(0), y, z);
  const Vec3<T> pb = detail::axis_rotate(chain.base_axis, cos(q[1]), sin(q[1]), pf);
  const Vec3<T> pm = chain.mount_position.cast<T>() + chain.mount_rotation.cast<T>() * pb;
  return detail::palm_rotate(chain.side, q[0], pm);
}

}  // namespace foldhand::model::inline kinematics
