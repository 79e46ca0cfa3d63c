#pragma once
// Outer dimensions of a hand in its reference posture, for the envelope constraint (the paper's
// 203 × 72 × 45 mm, Sec. II.C): palm adducted (every frame on its compression stop), compliant
// bases unloaded at β = 0, fingers extended (every flexion joint at its lower limit). The box is
// axis-aligned in the palm base frame: width along x, length along y, thickness along z, as
// Envelope's fields are defined (model/hand/hand.hpp).
//
// What is counted: each phalanx as a box (length × width × thickness, centred on the phalanx axis,
// the contact face at +thickness/2 as in finger_pose), each finger's mount point, the palm base
// axis point and the tendon holes of every frame (radius l1, layer · d). The palm's plates beyond
// the holes are not modelled, so the extent is a lower bound on a real palm's outline; the
// envelope check compares like with like as long as the palm's plates stay inside the fingers'
// span, which they do on the paper's hand.
#include <Eigen/Core>

#include "model/hand/hand.hpp"

namespace foldhand::model {

struct HandExtent {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  double width_m() const { return max.x() - min.x(); }
  double length_m() const { return max.y() - min.y(); }
  double thickness_m() const { return max.z() - min.z(); }
};

HandExtent hand_extent(const Hand& hand);

}  // namespace foldhand::model
