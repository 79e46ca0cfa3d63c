// Reference-posture bounding box of a hand (see hand_extent.hpp).
#include "model/hand/hand_extent.hpp"

#include <array>

#include "model/kinematics/finger_chain.hpp"
#include "model/kinematics/forward_kinematics.hpp"
#include "model/palm/palm_equilibrium.hpp"
#include "model/palm/palm_geometry.hpp"

namespace foldhand::model::inline hand {

HandExtent hand_extent(const Hand& hand, bool include_thumb) {
  // The finger named thumb, like grasp::thumb_index (model/grasp/grasp_configuration.hpp).
  const int thumb = include_thumb ? -1 : hand.finger_index("thumb");
  HandExtent box;
  bool first = true;
  const auto add = [&](const Eigen::Vector3d& p) {
    if (first) {
      box.min = box.max = p;
      first = false;
    } else {
      box.min = box.min.cwiseMin(p);
      box.max = box.max.cwiseMax(p);
    }
  };
  add(Eigen::Vector3d::Zero());  // the base axis point
  const PalmGeometry g = make_palm_geometry(hand);
  const PalmState closed = closed_palm(g);
  for (size_t j = 0; j < g.frames.size(); ++j)
    add(hole_position(g, static_cast<int>(j), closed.frame_angles[j]));
  for (size_t i = 0; i < hand.fingers.size(); ++i) {
    const Finger& f = hand.fingers[i];
    const FingerChain chain = make_finger_chain(hand, static_cast<int>(i));
    std::array<double, kMaxPhalanges + 2> q{};
    q[0] = closed.frame_angles[static_cast<size_t>(chain.frame)];
    q[1] = 0;
    for (int k = 0; k < chain.n; ++k) q[2 + k] = chain.joint_min[k];
    const FingerPose<double> pose = finger_pose(chain, q.data());
    add(pose.joint[0]);
    if (static_cast<int>(i) == thumb) continue;  // its mount point only (see the header)
    for (int k = 0; k < chain.n; ++k) {
      const Phalanx& ph = f.phalanges[static_cast<size_t>(k)];
      const Eigen::Matrix3d& r = pose.rotation[k];  // x joint axis, y along, z palmar
      for (int sx : {-1, 1})
        for (int sy : {0, 1})
          for (int sz : {-1, 1})
            add(pose.joint[k] + r.col(0) * (0.5 * sx * ph.width_m) + r.col(1) * (sy * ph.length_m) +
                r.col(2) * (0.5 * sz * ph.thickness_m));
    }
  }
  return box;
}

}  // namespace foldhand::model::inline hand
