#include "model/plot/hand_figure.hpp"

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

// ---------------------------------------------------------------------------------------------
// Drawing: a scene of layers (lines, filled polygons, points, arrows) in b_h, drawn by gnuplot in
// four panels. The three orthographic views plot two of the x y z columns; the perspective view
// plots the columns u v, a pinhole projection computed here (gnuplot's splot is orthographic).

// Colours per finger: distinct hues that stay apart for up to 8 fingers (ColorBrewer Set1 without
// its yellow, plus two), cycled beyond.
constexpr std::array<const char*, 8> kFingerColours = {"#e41a1c", "#377eb8", "#4daf4a", "#984ea3",
                                                       "#ff7f00", "#a65628", "#f781bf", "#17becf"};

const char* finger_colour(int i) {
  return kFingerColours[static_cast<size_t>(std::max(i, 0)) % kFingerColours.size()];
}

enum View : unsigned { kTop = 1, kSide = 2, kFront = 4, kPersp = 8, kAll = 15 };

struct Layer {
  enum Kind { kLines, kFilled, kPoints, kVectors } kind = kLines;
  std::vector<std::vector<Vector3d>> lines;  // kLines/kFilled (one polygon)/kPoints (one list)
  std::vector<Arrow> arrows;                 // kVectors
  std::string style;                         // gnuplot `with …` clause
  unsigned views = kAll;
};

struct KeyEntry {
  std::string with;  // e.g. "lines lw 3 lc rgb '#e41a1c'"
  std::string title;
};

struct Label {
  Vector3d at_m;
  std::string text;
  std::string style;  // e.g. "font ',9' tc rgb '#333333'"
  unsigned views = kAll;
};

struct Scene {
  std::string title;
  std::vector<std::string> subtitle;  // lines under the title
  std::vector<Layer> layers;
  std::vector<KeyEntry> keys;
  std::vector<Label> labels;
  bool axis_triad = true;
};

// A pinhole camera looking at the scene's centre from the palmar, thumb and proximal side.
struct Camera {
  Vector3d eye, right, up, forward;
  double focal = 1;
  Eigen::Vector2d project(const Vector3d& p) const {
    const Vector3d d = p - eye;
    const double zc = std::max(d.dot(forward), 1e-9);
    return {focal * d.dot(right) / zc, focal * d.dot(up) / zc};
  }
};

Camera make_camera(const Vector3d& lo, const Vector3d& hi) {
  const Vector3d centre = 0.5 * (lo + hi);
  const double radius = std::max(0.5 * (hi - lo).norm(), 1e-3);
  Camera c;
  // Palm towards the viewer, fingers up the image, turned towards the thumb side so that the
  // flexion (towards +z) shows.
  const Vector3d toward_eye = Vector3d(0.9, -0.35, 1.0).normalized();
  const double distance = 3.2 * radius;  // mild perspective: the far end ≈ 1.6× smaller
  c.eye = centre + distance * toward_eye;
  c.forward = -toward_eye;
  c.right = c.forward.cross(Vector3d::UnitY()).normalized();
  c.up = c.right.cross(c.forward);
  c.focal = distance;  // image units ≈ metres at the scene's centre
  return c;
}

// The smallest of 1, 2, 2.5, 5 × 10^k (in mm) that is ≥ `at_least`.
double nice_step(double at_least) {
  if (!(at_least > 0)) return 1;
  const double p = std::pow(10.0, std::floor(std::log10(at_least)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * p >= at_least * (1 - 1e-9)) return m * p;
  return 10 * p;
}

std::string num(double v) {
  return io::fmt("%.6g", std::abs(v) < 1e-9 ? 0.0 : v);
}

struct Panel {
  const char* title;
  const char* columns;  // lines/points
  const char* vector_columns;
  const char* xlabel;
  const char* ylabel;
  int h, v;  // indices into x y z of the horizontal and vertical axes (−1: perspective)
  View view;
};

constexpr std::array<Panel, 4> kPanels = {{
    {"palmar view (from +z)", "1:2", "1:2:6:7", "x [mm]", "y [mm]", 0, 1, kTop},
    {"perspective (from the palmar and thumb side)", "4:5", "4:5:9:10", "", "", -1, -1, kPersp},
    {"front view (from -y, looking distally)", "1:3", "1:3:6:8", "x [mm]", "z [mm]", 0, 2, kFront},
    {"side view (from +x, the thumb side)", "2:3", "2:3:7:8", "y [mm]", "z [mm]", 1, 2, kSide},
}};

void render_scene(const Scene& scene, const std::string& png_path, int width, int height) {
  // Extent over everything drawn, in metres.
  Vector3d lo = Vector3d::Constant(std::numeric_limits<double>::infinity());
  Vector3d hi = -lo;
  auto grow = [&](const Vector3d& p) {
    if (!p.allFinite()) return;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const auto& l : scene.layers) {
    for (const auto& pl : l.lines)
      for (const auto& p : pl) grow(p);
    for (const auto& a : l.arrows) {
      grow(a.origin_m);
      grow(a.origin_m + a.direction_m);
    }
  }
  grow(Vector3d::Zero());  // the fan axis / origin is always in view
  if (!lo.allFinite()) lo = hi = Vector3d::Zero();
  // Half-widths of at least 5 mm so a flat set still has a frame.
  for (int k = 0; k < 3; ++k) {
    const double c = 0.5 * (lo[k] + hi[k]);
    const double h = std::max(0.5 * (hi[k] - lo[k]), 0.005);
    lo[k] = c - h;
    hi[k] = c + h;
  }
  const Camera cam = make_camera(lo, hi);

  // Data files: lines/points "x y z u v" (mm), arrows "x y z u v dx dy dz du dv".
  std::vector<io::GnuplotData> data;
  Eigen::Vector2d plo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d phi = -plo;
  auto row = [&](std::ostringstream& o, const Vector3d& p) {
    const Eigen::Vector2d uv = cam.project(p);
    plo = plo.cwiseMin(uv);
    phi = phi.cwiseMax(uv);
    o << num(p.x() * 1e3) << ' ' << num(p.y() * 1e3) << ' ' << num(p.z() * 1e3) << ' '
      << num(uv.x() * 1e3) << ' ' << num(uv.y() * 1e3);
  };
  Scene s = scene;
  if (s.axis_triad) {
    // A small x/y/z triad at the origin for the perspective view.
    const double len = 0.12 * (hi - lo).maxCoeff();
    Layer t;
    t.kind = Layer::kVectors;
    t.views = kPersp;
    t.style = "vectors head filled size screen 0.008,20 lw 1.5 lc rgb '#555555'";
    for (int k = 0; k < 3; ++k) {
      t.arrows.push_back({-1, Vector3d::Zero(), len * Vector3d::Unit(k)});
      s.labels.push_back({len * 1.15 * Vector3d::Unit(k), std::string(1, char('x' + k)),
                          "font ',11' tc rgb '#555555' center", kPersp});
    }
    s.layers.push_back(t);
  }
  for (size_t i = 0; i < s.layers.size(); ++i) {
    const Layer& l = s.layers[i];
    std::ostringstream o;
    if (l.kind == Layer::kVectors) {
      for (const auto& a : l.arrows) {
        row(o, a.origin_m);
        const Eigen::Vector2d uv0 = cam.project(a.origin_m);
        const Eigen::Vector2d uv1 = cam.project(a.origin_m + a.direction_m);
        plo = plo.cwiseMin(uv1);
        phi = phi.cwiseMax(uv1);
        o << ' ' << num(a.direction_m.x() * 1e3) << ' ' << num(a.direction_m.y() * 1e3) << ' '
          << num(a.direction_m.z() * 1e3) << ' ' << num((uv1 - uv0).x() * 1e3) << ' '
          << num((uv1 - uv0).y() * 1e3) << '\n';
      }
    } else {
      for (size_t k = 0; k < l.lines.size(); ++k) {
        if (k) o << '\n';
        for (const auto& p : l.lines[k]) {
          row(o, p);
          o << '\n';
        }
      }
    }
    data.push_back({"l" + std::to_string(i) + ".dat", o.str()});
  }
  for (const auto& lb : s.labels) {
    const Eigen::Vector2d uv = cam.project(lb.at_m);
    plo = plo.cwiseMin(uv);
    phi = phi.cwiseMax(uv);
  }

  // Layout: 2 × 2 panels on the left 81 % of the canvas, the legend in its own column at the
  // right (keys drawn large there, never over the data), the title across the top.
  // Title and subtitle lines placed in pixels so that they fit any canvas height.
  const double title_px = 22, line_px = 17;
  const double top = (title_px + 14 + line_px * double(s.subtitle.size()) + 12) / height;
  const double key_w = std::max(0.19, 215.0 / width);  // room for an 11-point key line
  const double pw = (1 - key_w) / 2, ph = (1 - top) / 2;
  std::string g;
  g += "set encoding utf8\nset tics font ',9'\nset format '%g'\nset grid lc rgb '#e6e6e6'\n";
  g += "set label 1 " + io::gnuplot_quote(s.title) + " at screen 0.5," +
       num(1 - title_px / height) + " center font ',14' noenhanced\n";
  for (size_t k = 0; k < s.subtitle.size(); ++k)
    g += "set label " + std::to_string(2 + k) + " " + io::gnuplot_quote(s.subtitle[k]) +
         " at screen 0.5," + num(1 - (title_px + 18 + line_px * double(k)) / height) +
         " center font ',10' noenhanced\n";
  g += "set multiplot\nunset key\n";
  const double margin_px_h = 75, margin_px_v = 60;  // room for tic labels and axis labels
  for (size_t pi = 0; pi < kPanels.size(); ++pi) {
    const Panel& p = kPanels[pi];
    const double ox = (pi % 2) * pw, oy = (pi < 2 ? ph : 0.0);
    g += "set origin " + num(ox) + "," + num(oy) + "\nset size " + num(pw) + "," + num(ph) + "\n";
    g += "set title " + io::gnuplot_quote(p.title) + " font ',11' noenhanced\n";
    g += "set size ratio -1\n";
    double hlo, hhi, vlo, vhi;
    if (p.h >= 0) {
      hlo = lo[p.h] * 1e3, hhi = hi[p.h] * 1e3, vlo = lo[p.v] * 1e3, vhi = hi[p.v] * 1e3;
    } else {
      hlo = plo.x() * 1e3, hhi = phi.x() * 1e3, vlo = plo.y() * 1e3, vhi = phi.y() * 1e3;
    }
    const double pad = 0.06 * std::max(hhi - hlo, vhi - vlo);
    hlo -= pad, hhi += pad, vlo -= pad, vhi += pad;
    g += "set xrange [" + num(hlo) + ":" + num(hhi) + "]\nset yrange [" + num(vlo) + ":" +
         num(vhi) + "]\n";
    if (p.h >= 0) {
      // Equal scale: the panel's pixels per mm decide the tic spacing, so labels never touch
      // (≥ 45 px apart horizontally, ≥ 26 px vertically: a 9-point label is ≤ 30 × 13 px).
      const double wpx = pw * width - margin_px_h, hpx = ph * height - margin_px_v - 30;
      const double scale = std::min(wpx / (hhi - hlo), hpx / (vhi - vlo));
      g += "set border\nset xtics " + num(nice_step(45 / scale)) + "\nset ytics " +
           num(nice_step(26 / scale)) + "\nset xlabel '" + p.xlabel + "'\nset ylabel '" + p.ylabel +
           "'\nset grid\n";
    } else {
      g += "unset border\nunset xtics\nunset ytics\nunset xlabel\nunset ylabel\nunset grid\n";
    }
    int nlabel = 10;
    for (const auto& lb : s.labels) {
      if (!(lb.views & p.view)) continue;
      double a, b;
      if (p.h >= 0) {
        a = lb.at_m[p.h] * 1e3, b = lb.at_m[p.v] * 1e3;
      } else {
        const Eigen::Vector2d uv = cam.project(lb.at_m);
        a = uv.x() * 1e3, b = uv.y() * 1e3;
      }
      g += "set label " + std::to_string(nlabel++) + " " + io::gnuplot_quote(lb.text) + " at " +
           num(a) + "," + num(b) + " " + lb.style + " noenhanced front\n";
    }
    std::string plot;
    for (size_t i = 0; i < s.layers.size(); ++i) {
      const Layer& l = s.layers[i];
      if (!(l.views & p.view)) continue;
      if (!plot.empty()) plot += ", \\\n  ";
      plot += "'l" + std::to_string(i) + ".dat' using " +
              (l.kind == Layer::kVectors ? p.vector_columns : p.columns) + " with " + l.style;
    }
    g += plot.empty() ? "plot NaN notitle\n" : "plot " + plot + "\n";
    for (int k = 10; k < nlabel; ++k) g += "unset label " + std::to_string(k) + "\n";
    if (pi == 0)
      for (size_t k = 0; k <= s.subtitle.size(); ++k)
        g += "unset label " + std::to_string(1 + k) + "\n";
  }
  // The legend column: NaN curves carrying only their key sample.
  g += "set origin " + num(1 - key_w) + ",0\nset size " + num(key_w) + "," + num(1 - top) + "\n";
  g += "set size noratio\nunset title\nunset border\nunset xtics\nunset ytics\nunset xlabel\n"
       "unset ylabel\nunset grid\nset xrange [0:1]\nset yrange [0:1]\n";
  g += "set key at graph 0.02,0.99 left top Left reverse samplen 2.5 spacing 1.5 font ',11' "
       "noenhanced\n";
  std::string keys;
  for (const auto& k : s.keys) {
    if (!keys.empty()) keys += ", \\\n  ";
    keys += "NaN with " + k.with + " title " + io::gnuplot_quote(k.title);
  }
  g += keys.empty() ? "plot NaN notitle\n" : "plot " + keys + "\n";
  g += "unset multiplot\n";
  io::render_png(png_path, g, data, width, height);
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

std::vector<Vector3d> strided(const std::vector<Vector3d>& pts, size_t max) {
  if (max == 0 || pts.size() <= max) return pts;
  const size_t stride = (pts.size() + max - 1) / max;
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
    // Sparse sets (a grasp's few hundred contacts) drawn larger than dense clouds.
    const size_t n = pts.lines.back().size();
    pts.style = std::string("points pt 7 ps ") +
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
