// The reference-posture extent (envelope constraint): hand-computed boxes for simple hands, and
// the default hand inside the paper's 203 × 72 × 45 mm envelope (Sec. II.C).
#include <gtest/gtest.h>

#include <cmath>

#include "model/hand/default_hand.hpp"
#include "model/hand/hand_extent.hpp"

namespace fm = foldhand::model;

namespace {

// The default hand with only its middle finger (side-0 frame: no palm rotation), mounted at
// (0, 88, 0) mm with no rotation: the box is the finger's two phalanges straight along +y.
TEST(HandExtent, StraightMiddleFingerByHand) {
  fm::Hand h = fm::default_hand();
  const int middle = h.finger_index("middle");
  fm::Finger f = h.fingers[static_cast<size_t>(middle)];
  f.mount.position_m = Eigen::Vector3d(0, 0.088, 0);
  f.mount.rpy_rad = Eigen::Vector3d::Zero();
  h.fingers = {f};
  const fm::HandExtent e = fm::hand_extent(h);
  double len = 0, wmax = 0, tmax = 0;
  for (const auto& p : f.phalanges) {
    len += p.length_m;
    wmax = std::max(wmax, p.width_m);
    tmax = std::max(tmax, p.thickness_m);
  }
  EXPECT_NEAR(e.max.y(), 0.088 + len, 1e-12);
  // Tendon holes at the closed palm (φ = 0): x = l1·sin(side·hole angle).
  double hole_x = 0;
  for (const auto& fr : h.palm.frames)
    hole_x = std::max(hole_x, h.palm.hole_radius_l1_m * std::sin(fr.side * fr.hole_angle_rad));
  EXPECT_NEAR(e.max.x(), std::max(0.5 * wmax, hole_x), 1e-12);
  EXPECT_NEAR(e.min.y(), 0.0, 1e-12);  // the base axis point
  EXPECT_NEAR(e.max.z(), std::max(0.5 * tmax, 2 * h.palm.layer_offset_d_m),
              1e-12);  // thumb frame's layer 2
}

// Turning the finger's mount by 90° about z swings its length onto −x.
TEST(HandExtent, YawedFingerSwingsIntoWidth) {
  fm::Hand h = fm::default_hand();
  fm::Finger f = h.fingers[static_cast<size_t>(h.finger_index("middle"))];
  f.mount.position_m = Eigen::Vector3d(0, 0.05, 0);
  f.mount.rpy_rad = Eigen::Vector3d(0, 0, M_PI / 2);
  h.fingers = {f};
  const fm::HandExtent e = fm::hand_extent(h);
  const double len = f.phalanges[0].length_m + f.phalanges[1].length_m;
  EXPECT_NEAR(e.min.x(), -len, 1e-12);
}

TEST(HandExtent, DefaultHandFitsThePublishedEnvelope) {
  const fm::Hand h = fm::default_hand();
  const fm::HandExtent e = fm::hand_extent(h);
  EXPECT_LE(e.length_m(), 0.203);
  EXPECT_LE(e.width_m(), 0.072);
  EXPECT_LE(e.thickness_m(), 0.045);
  // And it is not a trivially small box: the five fingers span most of the palm's width.
  EXPECT_GT(e.width_m(), 0.060);
  EXPECT_GT(e.length_m(), 0.150);
}

}  // namespace
