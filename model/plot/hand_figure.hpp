#pragma once
// Pictures of a hand a designer can read (issue 14, item 7): the palm frames (the fan), the
// fingers in the reference posture and in a chosen posture, the fan's base axis, the finger mounts
// and the compliant-base axes, in three orthographic views (palmar x–y, side y–z, front x–z) and
// one true perspective view, in one PNG. The reachable and grasping workspace figures use the same
// four views with the hand drawn in.
//
// The geometry is a pure function (hand_figure_data) returning polylines in the palm base frame
// b_h, so tests check it against forward kinematics without gnuplot; the plot functions only draw
// it (io::render_png: atomic, throws std::runtime_error naming the file when gnuplot fails).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "model/hand/hand.hpp"
#include "model/palm/palm_table.hpp"

namespace foldhand::model::plot {

// Joint values of every finger and palm frame: q per finger in the FingerChain layout
// [φ, β, θ_1 … θ_n] (model/kinematics/finger_chain.hpp), φ being its frame's angle.
struct HandPosture {
  std::vector<double> frame_angles_rad;  // per Hand::palm.frames entry
  std::vector<std::vector<double>> q;    // per Hand::fingers entry
};

// Whether the palm folds: a palm servo that exists, a moving frame and a palm tendon. A fixed palm
// stays adducted in every posture.
bool palm_folds_for_plot(const Hand& hand);

// The reference posture: palm adducted (every moving frame on its compression stop), compliant
// bases at 0 and every flexion joint at 0 (the extended finger), each clamped into its range.
HandPosture reference_posture(const Hand& hand);

// A posture by fractions of the ranges: flexion joint k at min + f·(max − min), compliant base at
// min + b·(max − min), palm at the servo angle palm_frac × the fold table's travel (frame angles
// interpolated in `palm_table`, solved with 17 rows when it is null and the palm folds). Every
// fraction must lie in [0, 1] (std::invalid_argument otherwise).
HandPosture fractional_posture(const Hand& hand, double flexion_frac, double palm_frac,
                               double base_frac, const PalmTable* palm_table = nullptr);

// One drawn line in b_h (metres). `finger` / `frame` index the hand's lists (−1 when neither).
struct Polyline {
  int finger = -1;
  int frame = -1;
  std::vector<Eigen::Vector3d> points_m;
};

struct Arrow {
  int finger = -1;
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction_m = Eigen::Vector3d::Zero();  // the drawn arrow (length included)
};

// The hand in one posture.
struct HandDrawing {
  // One closed polygon per palm frame (first point repeated at the end): the plate at
  // z = layer·d, the convex outline of the fan axis point and the mounts of the fingers it carries
  // (each widened to the proximal phalanx's width), starting at the axis, rotated by Rz(−side·φ);
  // a frame without fingers is drawn from the axis to its tendon hole.
  std::vector<Polyline> frames;
  // One per finger: the flexion joint origins (the first is the mount) and the fingertip last,
  // exactly finger_pose()'s joint[0..n−1] and tip.
  std::vector<Polyline> fingers;
  // Per finger whose mount is off its plate's height: the post from the plate up to the mount.
  std::vector<Polyline> posts;
  std::vector<Eigen::Vector3d> mounts;  // per finger, = fingers[i].points_m.front()
  std::vector<Arrow> base_axes;         // per finger: the compliant-base axis at the mount
};

HandDrawing draw_hand(const Hand& hand, const HandPosture& posture, double arrow_length_m = 0.015);

// The fan's base axis: x = y = 0, along z, 15 mm beyond the lowest plate and the highest mount.
Polyline fan_axis(const Hand& hand);

struct HandFigureOptions {
  double flexion_frac = 0.5;
  double palm_frac = 0.5;
  double base_frac = 0.5;
  const PalmTable* palm_table = nullptr;  // the fold table when the caller has one
  std::string title;                      // "" → "<hand name>: reference and posed"
  int width = 1600, height = 1200;
};

struct HandFigure {
  HandPosture reference_posture, posture;
  HandDrawing reference, posed;
  Polyline fan_axis;
  std::string posture_label;  // e.g. "flexion 0.5, palm 0.5 of travel, base 0.5 of range"
};

HandFigure hand_figure_data(const Hand& hand, const HandFigureOptions& options = {});

// `foldhand hand plot` and the study's hand figure. Any hand (1–8 fingers, 2–4 phalanges, fixed
// or folding palm).
void plot_hand(const Hand& hand, const std::string& png_path,
               const HandFigureOptions& options = {});

// A labelled point cloud (a finger's workspace samples, a grasp's contacts) in b_h, metres.
struct PointSet {
  std::string label;
  std::vector<Eigen::Vector3d> points_m;
  int finger = -1;  // colours the set like that finger; −1: by its position in the list
};

// Point sets in the four views with the hand drawn in its reference posture (thin grey), one
// colour per set, the legend keys drawn large. At most `max_points_per_set` points of each set are
// drawn (evenly strided). `hand` may be null (no hand drawn).
void plot_points_with_hand(const Hand* hand, const std::vector<PointSet>& sets,
                           const std::string& png_path, const std::string& title,
                           size_t max_points_per_set = 6000, int width = 1600, int height = 1200);

// The grasping workspace (Fig. 3e): the contact points of the grasp instances, one set per finger
// when the caller has them split (set.finger names the finger), with the hand drawn in.
void plot_grasp_workspace(const Hand& hand, const std::vector<PointSet>& sets,
                          const std::string& png_path, const std::string& title);
// The same for one unsplit set of points (GraspResult::grasp_points).
void plot_grasp_workspace(const Hand& hand, const std::vector<Eigen::Vector3d>& points,
                          const std::string& png_path, const std::string& title);

}  // namespace foldhand::model::plot
