#pragma once
// Outer dimensions of a hand in its reference posture, for the envelope constraint (the paper's
// 203 × 72 × 45 mm, Sec. II.C): palm adducted (every frame on its compression stop), compliant
// bases unloaded at β = 0, fingers extended (every flexion joint at its lower limit). The box is
// axis-aligned in the palm base frame: width along x, length along y, thickness along z, as
// Envelope's fields are defined (model/hand/hand.hpp).
//
// The thumb (the finger named "thumb", as grasp::thumb_index finds it) is left out by default,
// all but its mount point: anthropometry measures hand length (wrist crease to the middle
// fingertip), hand breadth (across the metacarpals) and hand thickness (at the metacarpals) without
// the thumb (ISO 7250-1's "hand length" and "hand breadth at metacarpals"; Garrett 1971, Human
// Factors 13(2), "hand thickness at metacarpale III"), and the paper's 203 × 72 × 45 mm are read
// that way (MODEL-NOTES §6: the 72 mm is the breadth). An opposing thumb stands 60–70° out of the
// palm plane, so counted it would set the thickness; its base, where it joins the palm, still
// counts. `include_thumb` = true boxes the whole hand.
//
// What is counted: each phalanx as a box (length × width × thickness, centred on the phalanx axis,
// the contact face at +thickness/2 as in finger_pose), each finger's mount point, the palm base
// axis point and the tendon holes of every frame (radius l1, layer · d). The palm's plates beyond
// the holes are not modelled, so the extent is a lower bound on a real palm's outline; the
// envelope check compares like with like as long as the palm's plates stay inside the fingers'
// span, which they do on the paper's hand.
#include <Eigen/Core>

#include "model/hand/hand.hpp"

namespace foldhand::model::inline hand {

struct HandExtent {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  double width_m() const { return max.x() - min.x(); }
  double length_m() const { return max.y() - min.y(); }
  double thickness_m() const { return max.z() - min.z(); }
};

HandExtent hand_extent(const Hand& hand, bool include_thumb = false);

}  // namespace foldhand::model::inline hand
