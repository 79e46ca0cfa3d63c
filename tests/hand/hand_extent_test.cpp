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

// The thumb is measured the anthropometric way (hand_extent.hpp): its phalanges are left out, its
// mount point is kept. A thumb swung to stick 100 mm out along +x and +z changes nothing but what
// its mount point reaches; with include_thumb the box grows to the thumb's straight tip, computed
// here by hand from the mount and the phalanx boxes.
TEST(HandExtent, ThumbIsLeftOutButItsMountCounts) {
  fm::Hand h = fm::default_hand();
  const int t = h.finger_index("thumb");
  ASSERT_GE(t, 0);
  fm::Hand without = h;
  without.fingers.erase(without.fingers.begin() + t);
  const fm::HandExtent base = fm::hand_extent(without);
  fm::Finger& th = h.fingers[static_cast<size_t>(t)];
  // Roll 90° stands the straight thumb up: its length runs along +z. Its mount lies inside the
  // thumb-less box, so that box is unchanged.
  th.mount.position_m = Eigen::Vector3d(0.005, 0.04, 0.0);
  th.mount.rpy_rad = Eigen::Vector3d(M_PI / 2, 0, 0);
  const fm::HandExtent e = fm::hand_extent(h);
  EXPECT_NEAR((e.min - base.min).norm(), 0.0, 1e-12);
  EXPECT_NEAR((e.max - base.max).norm(), 0.0, 1e-12);
  // Whole hand: the straight thumb's length along +z, plus the mount height (0) and half the
  // palmar-face offset of its boxes, which after the roll lie along −y, not z.
  const fm::HandExtent all = fm::hand_extent(h, true);
  double len = 0;
  for (const auto& p : th.phalanges) len += p.length_m;
  EXPECT_NEAR(all.max.z(), len, 1e-12);
  // A mount outside the thumb-less box extends it even without the thumb's phalanges.
  th.mount.position_m = Eigen::Vector3d(0.06, 0.04, 0.0);
  EXPECT_NEAR(fm::hand_extent(h).max.x(), 0.06, 1e-12);
  // A hand without a finger named thumb is boxed whole.
  fm::Hand renamed = h;
  renamed.fingers[static_cast<size_t>(t)].name = "first";
  EXPECT_NEAR(fm::hand_extent(renamed).max.z(), len, 1e-12);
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
