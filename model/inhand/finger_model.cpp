// The in-hand model's fingers (finger_model.hpp).
#include "model/inhand/finger_model.hpp"

#include "model/statics/dorsal_spring.hpp"

namespace foldhand::model::inhand {

void base_axis(const FingerChain& c, double phi, Eigen::Vector3d& point, Eigen::Vector3d& axis) {
  const Eigen::Matrix3d palm =
      c.side == 0 ? Eigen::Matrix3d::Identity() : Eigen::Matrix3d(rot_z(-double(c.side) * phi));
  point = palm * c.mount_position;
  axis = palm * c.mount_rotation * c.base_axis;
}

std::array<double, kMaxPhalanges> free_path(const FingerModel& fm, double tension) {
  std::array<double, kMaxPhalanges> th{};
  const FingerChain& c = fm.chain;
  for (int k = 0; k < c.n; ++k) {
    const Phalanx& ph = fm.finger->phalanges[static_cast<size_t>(k)];
    auto f = [&](double a) {
      return tension * ph.tendon_moment_arm_m + dorsal_spring_torque(ph.dorsal, a);
    };
    double lo = c.joint_min[k], hi = c.joint_max[k];
    if (f(lo) <= 0) {
      th[k] = lo;
    } else if (f(hi) >= 0) {
      th[k] = hi;
    } else {
      for (int it = 0; it < 60; ++it) {
        const double m = 0.5 * (lo + hi);
        (f(m) > 0 ? lo : hi) = m;
      }
      th[k] = 0.5 * (lo + hi);
    }
  }
  return th;
}

Fingers make_fingers(const Hand& hand) {
  Fingers fingers;
  for (int i = 0; i < kF; ++i) {
    FingerModel& fm = fingers[i];
    fm.finger = &hand.fingers[static_cast<size_t>(i)];
    fm.chain = make_finger_chain(hand, i);
    fm.k_beta = fm.finger->base.spring.rate_nm_per_rad;
    fm.beta0 = fm.finger->base.spring.unloaded_angle_rad;
  }
  return fingers;
}

}  // namespace foldhand::model::inhand
