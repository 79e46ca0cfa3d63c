#include "model/plot/hand_figure.hpp"

#include "model/plot/scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "model/io/gnuplot.hpp"
#include "model/io/text_format.hpp"
#include "model/kinematics/finger_chain.hpp"
#include "model/kinematics/forward_kinematics.hpp"
#include "model/kinematics/rotation.hpp"
#include "model/palm/palm_equilibrium.hpp"
#include "model/palm/palm_folds.hpp"
#include "model/palm/palm_geometry.hpp"
#include "model/palm/palm_interpolator.hpp"

namespace foldhand::model::plot {
namespace {

using Eigen::Vector3d;

// Rz(−side·φ): a metacarpal frame's rotation about the fan axis (Eq. 1).
Eigen::Matrix3d frame_rotation(int side, double phi) {
  return side == 0 ? Eigen::Matrix3d::Identity() : rot_z(-double(side) * phi);
}

double lerp_frac(double lo, double hi, double f) {
  return lo + f * (hi - lo);
}

void check_frac(double f, const char* what) {
  if (!std::isfinite(f) || f < 0 || f > 1)
    throw std::invalid_argument(std::string(what) + " must be a number in [0, 1]");
}

// Colours per finger: distinct hues that stay apart for up to 8 fingers (ColorBrewer Set1 without
// its yellow, plus two), cycled beyond.
constexpr std::array<const char*, 8> kFingerColours = {"#e41a1c", "#377eb8", "#4daf4a", "#984ea3",
                                                       "#ff7f00", "#a65628", "#f781bf", "#17becf"};

const char* finger_colour(int i) {
  return kFingerColours[static_cast<size_t>(std::max(i, 0)) % kFingerColours.size()];
}

// ---- the hand as layers ----

std::string rgb(const char* c) {
  return std::string("rgb '") + c + "'";
}

// The hand in its reference posture as context for point clouds: dark grey lines on a white halo,
// so that they stay visible on top of dense clouds of any colour.
void add_context_hand(Scene& s, const Hand& hand) {
  const HandDrawing d = draw_hand(hand, reference_posture(hand));
  std::vector<std::vector<Vector3d>> palm, fingers;
  for (const auto& f : d.frames) palm.push_back(f.points_m);
  for (const auto& f : d.posts) palm.push_back(f.points_m);
  for (const auto& f : d.fingers) fingers.push_back(f.points_m);
  auto add = [&](const std::vector<std::vector<Vector3d>>& lines, const std::string& style) {
    Layer l;
    l.lines = lines;
    l.style = style;
    s.layers.push_back(l);
  };
  add(palm, "lines lw 3.5 lc rgb '#ffffff'");
  add(fingers, "lines lw 4.5 lc rgb '#ffffff'");
  add(palm, "lines lw 1.2 lc rgb '#505050'");
  add(fingers, "linespoints lw 2 pt 7 ps 0.5 lc rgb '#303030'");
  add({fan_axis(hand).points_m}, "lines lw 1.5 dt '-.' lc rgb '#000000'");
  Layer axis_mark;
  axis_mark.kind = Layer::kPoints;
  axis_mark.views = kTop;
  axis_mark.style = "points pt 6 ps 1.8 lw 1.5 lc rgb '#000000'";
  axis_mark.lines.push_back({Vector3d::Zero()});
  s.layers.push_back(axis_mark);
  s.keys.push_back({"linespoints lw 2 pt 7 ps 0.7 lc rgb '#303030'", "hand (reference)"});
  s.keys.push_back({"lines lw 1.5 dt '-.' lc rgb '#000000'", "fan axis"});
}

// Every stride-th point, the stride odd: an even one would plot a slice of a Sobol' sample in
// index order (workspace_export.cpp: stride_for).
std::vector<Vector3d> strided(const std::vector<Vector3d>& pts, size_t max) {
  if (max == 0 || pts.size() <= max) return pts;
  const size_t stride = ((pts.size() + max - 1) / max) | 1;
  std::vector<Vector3d> out;
  for (size_t k = 0; k < pts.size(); k += stride) out.push_back(pts[k]);
  return out;
}

// The plate's outline: the convex hull (x–y, at height z) of the fan axis point and the corners,
// counter-clockwise from the axis point and closed, so a frame carrying several fingers is one
// clean plate. Andrew's monotone chain.
std::vector<Vector3d> plate_outline(std::vector<Vector3d> pts, double z) {
  pts.push_back(Vector3d(0, 0, z));
  std::sort(pts.begin(), pts.end(), [](const Vector3d& a, const Vector3d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto cross = [](const Vector3d& o, const Vector3d& a, const Vector3d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Vector3d> h(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k > 1 ? k - 1 : k);  // the last point repeats the first
  // Start at the axis point when it is on the outline (it is unless mounts surround the axis).
  const auto axis =
      std::find_if(h.begin(), h.end(), [](const Vector3d& p) { return p.x() == 0 && p.y() == 0; });
  if (axis != h.end()) std::rotate(h.begin(), axis, h.end());
  h.push_back(h.front());
  return h;
}

}  // namespace

bool palm_folds_for_plot(const Hand& hand) {
  // The project's one rule (model/palm/palm_folds.hpp), plus what the fold table needs to be
  // solved.
  return palm_folds(hand) && hand.servo_index(hand.palm.servo) >= 0 &&
         hand.palm.pulley_radius_m > 0;
}

HandPosture reference_posture(const Hand& hand) {
  HandPosture h;
  for (const PalmFrame& f : hand.palm.frames)
    h.frame_angles_rad.push_back(f.side == 0 ? 0.0 : f.abduction_min_rad);
  for (size_t i = 0; i < hand.fingers.size(); ++i) {
    const Finger& f = hand.fingers[i];
    const int frame = hand.frame_index(f.frame);
    std::vector<double> q;
    q.push_back(frame >= 0 ? h.frame_angles_rad[static_cast<size_t>(frame)] : 0.0);
    q.push_back(std::clamp(0.0, f.base.min_rad, std::max(f.base.min_rad, f.base.max_rad)));
    for (const Phalanx& p : f.phalanges)
      q.push_back(std::clamp(0.0, p.joint_min_rad, std::max(p.joint_min_rad, p.joint_max_rad)));
    h.q.push_back(std::move(q));
  }
  return h;
}

HandPosture fractional_posture(const Hand& hand, double flexion_frac, double palm_frac,
                               double base_frac, const PalmTable* palm_table) {
  check_frac(flexion_frac, "the flexion fraction");
  check_frac(palm_frac, "the palm fraction");
  check_frac(base_frac, "the base fraction");
  HandPosture h = reference_posture(hand);
  if (palm_folds_for_plot(hand) && palm_frac > 0) {
    PalmTable own;
    if (!palm_table) {
      own = palm_fold_table(hand, 17);
      palm_table = &own;
    }
    if (palm_table->rows.size() >= 2 &&
        palm_table->rows.front().frame_angles_rad.size() == hand.palm.frames.size()) {
      const PalmInterpolator interp(*palm_table);
      for (size_t j = 0; j < hand.palm.frames.size(); ++j)
        h.frame_angles_rad[j] =
            interp.frame_angle(static_cast<int>(j), palm_frac * interp.max_servo_angle());
    }
  }
  for (size_t i = 0; i < hand.fingers.size(); ++i) {
    const Finger& f = hand.fingers[i];
    const int frame = hand.frame_index(f.frame);
    auto& q = h.q[i];
    q[0] = frame >= 0 ? h.frame_angles_rad[static_cast<size_t>(frame)] : 0.0;
    q[1] = lerp_frac(f.base.min_rad, f.base.max_rad, base_frac);
    for (size_t k = 0; k < f.phalanges.size(); ++k)
      q[2 + k] =
          lerp_frac(f.phalanges[k].joint_min_rad, f.phalanges[k].joint_max_rad, flexion_frac);
  }
  return h;
}

HandDrawing draw_hand(const Hand& hand, const HandPosture& posture, double arrow_length_m) {
  if (posture.q.size() != hand.fingers.size() ||
      posture.frame_angles_rad.size() != hand.palm.frames.size())
    throw std::invalid_argument("draw_hand: the posture does not match the hand");
  const Palm& palm = hand.palm;
  HandDrawing d;
  std::vector<FingerChain> chains;
  for (size_t i = 0; i < hand.fingers.size(); ++i) {
    const FingerChain c = make_finger_chain(hand, static_cast<int>(i));
    if (posture.q[i].size() != static_cast<size_t>(c.dofs()))
      throw std::invalid_argument("draw_hand: the posture of finger '" + c.name +
                                  "' has the wrong number of joints");
    const FingerPose<double> pose = finger_pose(c, posture.q[i].data());
    Polyline line;
    line.finger = static_cast<int>(i);
    line.frame = c.frame;
    for (int k = 0; k < pose.n; ++k) line.points_m.push_back(pose.joint[k]);
    line.points_m.push_back(pose.tip);
    d.mounts.push_back(line.points_m.front());
    // The compliant base turns about palm·M·axis, whatever β is (a rotation keeps its own axis).
    const Eigen::Matrix3d palm_r = frame_rotation(c.side, posture.q[i][0]);
    Arrow a;
    a.finger = static_cast<int>(i);
    a.origin_m = line.points_m.front();
    a.direction_m = arrow_length_m * (palm_r * c.mount_rotation * c.base_axis).normalized();
    d.base_axes.push_back(a);
    d.fingers.push_back(std::move(line));
    chains.push_back(c);
  }
  for (size_t j = 0; j < palm.frames.size(); ++j) {
    const PalmFrame& fr = palm.frames[j];
    const double z = fr.layer * palm.layer_offset_d_m;
    const Eigen::Matrix3d r = frame_rotation(fr.side, posture.frame_angles_rad[j]);
    // Plate corners in the metacarpal frame: each mount widened to its proximal phalanx's width,
    // at the plate's height; sorted by angle about the axis so the polygon does not cross itself.
    std::vector<Vector3d> corners;
    for (size_t i = 0; i < hand.fingers.size(); ++i) {
      if (chains[i].frame != static_cast<int>(j)) continue;
      const Finger& f = hand.fingers[i];
      const Vector3d m = f.mount.position_m;
      const double w =
          f.phalanges.empty() || !(f.phalanges[0].width_m > 0) ? 0.010 : f.phalanges[0].width_m;
      corners.push_back(Vector3d(m.x() - 0.5 * w, m.y(), z));
      corners.push_back(Vector3d(m.x() + 0.5 * w, m.y(), z));
      if (std::abs(m.z() - z) > 1e-6) {
        Polyline post;
        post.finger = static_cast<int>(i);
        post.frame = static_cast<int>(j);
        post.points_m = {r * Vector3d(m.x(), m.y(), z), r * m};
        d.posts.push_back(std::move(post));
      }
    }
    if (corners.empty()) {
      // No finger: the plate out to the tendon hole (at side·ψ from +y, radius l1).
      const double a = fr.side == 0 ? fr.hole_angle_rad : fr.side * fr.hole_angle_rad;
      const double l1 = palm.hole_radius_l1_m > 0 ? palm.hole_radius_l1_m : 0.02;
      corners.push_back(Vector3d(l1 * std::sin(a), l1 * std::cos(a), z));
    }
    Polyline plate;
    plate.frame = static_cast<int>(j);
    for (const auto& c : plate_outline(corners, z)) plate.points_m.push_back(r * c);
    d.frames.push_back(std::move(plate));
  }
  return d;
}

Polyline fan_axis(const Hand& hand) {
  double zlo = 0, zhi = 0;
  for (const PalmFrame& f : hand.palm.frames) {
    zlo = std::min(zlo, f.layer * hand.palm.layer_offset_d_m);
    zhi = std::max(zhi, f.layer * hand.palm.layer_offset_d_m);
  }
  for (const Finger& f : hand.fingers) {
    zlo = std::min(zlo, f.mount.position_m.z());
    zhi = std::max(zhi, f.mount.position_m.z());
  }
  Polyline p;
  p.points_m = {Vector3d(0, 0, zlo - 0.015), Vector3d(0, 0, zhi + 0.015)};
  return p;
}

HandFigure hand_figure_data(const Hand& hand, const HandFigureOptions& o) {
  HandFigure f;
  f.reference_posture = reference_posture(hand);
  f.posture = fractional_posture(hand, o.flexion_frac, o.palm_frac, o.base_frac, o.palm_table);
  f.reference = draw_hand(hand, f.reference_posture);
  f.posed = draw_hand(hand, f.posture);
  f.fan_axis = fan_axis(hand);
  char b[200];
  std::snprintf(b, sizeof b,
                "flexion %.2f of each joint's range, compliant bases %.2f of their range, ",
                o.flexion_frac, o.base_frac);
  f.posture_label = b;
  if (palm_folds_for_plot(hand)) {
    std::snprintf(b, sizeof b, "palm %.2f of its fold travel", o.palm_frac);
    f.posture_label += b;
  } else {
    f.posture_label += "palm fixed: it does not fold";
  }
  return f;
}

void plot_hand(const Hand& hand, const std::string& png_path, const HandFigureOptions& o) {
  const HandFigure f = hand_figure_data(hand, o);
  Scene s;
  s.title = o.title.empty() ? hand.name + ": palm, fingers, mounts and axes" : o.title;
  s.subtitle = {"solid: posed, " + f.posture_label,
                "dashed: reference, every joint extended, compliant bases at 0, palm adducted"};
  // Palm plates: posed filled (translucent) with an outline, reference as dashed outlines.
  for (const auto& pl : f.posed.frames) {
    Layer fill;
    fill.kind = Layer::kFilled;
    fill.style = "filledcurves closed fs transparent solid 0.35 noborder lc rgb '#c8a96e'";
    fill.lines.push_back(pl.points_m);
    s.layers.push_back(fill);
  }
  Layer ref_frames, posed_frames;
  ref_frames.style = "lines lw 1 dt 2 lc rgb '#7f7f7f'";
  posed_frames.style = "lines lw 1.5 lc rgb '#8c6d31'";
  for (const auto& pl : f.reference.frames) ref_frames.lines.push_back(pl.points_m);
  for (const auto& pl : f.reference.posts) ref_frames.lines.push_back(pl.points_m);
  for (const auto& pl : f.posed.frames) posed_frames.lines.push_back(pl.points_m);
  for (const auto& pl : f.posed.posts) posed_frames.lines.push_back(pl.points_m);
  s.layers.push_back(ref_frames);
  s.layers.push_back(posed_frames);
  Layer axis;
  axis.style = "lines lw 2 dt '-.' lc rgb '#000000'";
  axis.lines.push_back(f.fan_axis.points_m);
  s.layers.push_back(axis);
  Layer axis_mark;
  axis_mark.kind = Layer::kPoints;
  axis_mark.views = kTop;
  axis_mark.style = "points pt 6 ps 2 lw 2 lc rgb '#000000'";
  axis_mark.lines.push_back({Vector3d::Zero()});
  s.layers.push_back(axis_mark);
  for (size_t i = 0; i < hand.fingers.size(); ++i) {
    const std::string c = rgb(finger_colour(static_cast<int>(i)));
    Layer ref, posed;
    ref.style = "lines lw 1.5 dt 2 lc " + c;
    ref.lines.push_back(f.reference.fingers[i].points_m);
    posed.style = "linespoints lw 3 pt 7 ps 0.8 lc " + c;
    posed.lines.push_back(f.posed.fingers[i].points_m);
    s.layers.push_back(ref);
    s.layers.push_back(posed);
    s.keys.push_back({"linespoints lw 3 pt 7 ps 1 lc " + c, hand.fingers[i].name});
    // The finger's name beyond its extended tip in the palmar view.
    const auto& rp = f.reference.fingers[i].points_m;
    const Vector3d dir = (rp.back() - rp[rp.size() - 2]).normalized();
    s.labels.push_back(
        {rp.back() + 0.008 * dir, hand.fingers[i].name, "font ',9' tc " + c + " center", kTop});
  }
  Layer mounts;
  mounts.kind = Layer::kPoints;
  mounts.style = "points pt 5 ps 1.1 lc rgb '#000000'";
  mounts.lines.push_back(f.posed.mounts);
  s.layers.push_back(mounts);
  Layer bases;
  bases.kind = Layer::kVectors;
  bases.style = "vectors head filled size screen 0.006,25 lw 2 lc rgb '#1b7837'";
  bases.arrows = f.posed.base_axes;
  s.layers.push_back(bases);
  s.keys.push_back({"lines lw 1.5 dt 2 lc rgb '#555555'", "reference (dashed)"});
  s.keys.push_back(
      {"filledcurves closed fs transparent solid 0.35 noborder lc rgb '#c8a96e'", "palm, posed"});
  s.keys.push_back({"lines lw 1 dt 2 lc rgb '#7f7f7f'", "palm, adducted"});
  s.keys.push_back({"lines lw 2 dt '-.' lc rgb '#000000'", "fan axis"});
  s.keys.push_back({"points pt 5 ps 1.5 lc rgb '#000000'", "mounts"});
  s.keys.push_back({"vectors head filled lw 2 lc rgb '#1b7837'", "base axes"});
  render_scene(s, png_path, o.width, o.height);
}

void plot_points_with_hand(const Hand* hand, const std::vector<PointSet>& sets,
                           const std::string& png_path, const std::string& title,
                           size_t max_points_per_set, int width, int height) {
  Scene s;
  s.title = title;
  if (hand) {
    s.subtitle = {hand->name};
    add_context_hand(s, *hand);
  }
  for (size_t i = 0; i < sets.size(); ++i) {
    const std::string c = rgb(finger_colour(sets[i].finger >= 0 ? sets[i].finger : int(i)));
    Layer pts;
    pts.kind = Layer::kPoints;
    pts.lines.push_back(strided(sets[i].points_m, max_points_per_set));
    // Sparse sets (a grasp's few hundred contacts) drawn larger than dense clouds. Dense clouds
    // as squares: at 2–3 px a disc and a square look alike, and cairo draws 120 000 antialiased
    // discs (a workspace plot) in ≈ 1.2 s, squares in half that (gnuplot 5.4, this VM).
    const size_t n = pts.lines.back().size();
    pts.style = std::string(n < 2000 ? "points pt 7 ps " : "points pt 5 ps ") +
                (n < 2000   ? "0.6"
                 : n < 8000 ? "0.35"
                            : "0.25") +
                " lc " + c;
    // Behind the hand: insert before the context layers so the hand stays visible on top.
    s.layers.insert(s.layers.begin() + static_cast<long>(i), pts);
    s.keys.insert(s.keys.begin() + static_cast<long>(i),
                  KeyEntry{"points pt 7 ps 2.5 lc " + c, sets[i].label});
  }
  render_scene(s, png_path, width, height);
}

void plot_grasp_workspace(const Hand& hand, const std::vector<PointSet>& sets,
                          const std::string& png_path, const std::string& title) {
  plot_points_with_hand(&hand, sets, png_path, title, 20000);
}

void plot_grasp_workspace(const Hand& hand, const std::vector<Eigen::Vector3d>& points,
                          const std::string& png_path, const std::string& title) {
  plot_grasp_workspace(hand, {PointSet{"grasp contacts", points, 0}}, png_path, title);
}

}  // namespace foldhand::model::plot
