#include "model/plot/scene.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

#include "model/io/gnuplot.hpp"
#include "model/io/text_format.hpp"

namespace foldhand::model::plot {
namespace {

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

// The box drawn, in metres: everything in the layers and the origin (the fan axis is always in
// view), each half-width at least 5 mm so that a flat set still has a frame.
void scene_box(const Scene& scene, Vector3d& lo, Vector3d& hi) {
  lo = Vector3d::Constant(std::numeric_limits<double>::infinity());
  hi = -lo;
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
  grow(Vector3d::Zero());
  if (!lo.allFinite()) lo = hi = Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    const double c = 0.5 * (lo[k] + hi[k]);
    const double h = std::max(0.5 * (hi[k] - lo[k]), 0.005);
    lo[k] = c - h;
    hi[k] = c + h;
  }
}

// A small x/y/z triad at the origin for the perspective view.
void add_axis_triad(Scene& s, const Vector3d& lo, const Vector3d& hi) {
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

// The layers as gnuplot data files, lines/points "x y z u v" (mm), arrows
// "x y z u v dx dy dz du dv", and the box of the projected (u, v) image, labels included.
struct ProjectedLayers {
  std::vector<io::GnuplotData> data;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
};

ProjectedLayers project_layers(const Scene& s, const Camera& cam) {
  ProjectedLayers out;
  auto seen = [&](const Eigen::Vector2d& uv) {
    out.lo = out.lo.cwiseMin(uv);
    out.hi = out.hi.cwiseMax(uv);
  };
  auto row = [&](std::ostringstream& o, const Vector3d& p) {
    const Eigen::Vector2d uv = cam.project(p);
    seen(uv);
    o << num(p.x() * 1e3) << ' ' << num(p.y() * 1e3) << ' ' << num(p.z() * 1e3) << ' '
      << num(uv.x() * 1e3) << ' ' << num(uv.y() * 1e3);
  };
  for (size_t i = 0; i < s.layers.size(); ++i) {
    const Layer& l = s.layers[i];
    std::ostringstream o;
    if (l.kind == Layer::kVectors) {
      for (const auto& a : l.arrows) {
        row(o, a.origin_m);
        const Eigen::Vector2d uv0 = cam.project(a.origin_m);
        const Eigen::Vector2d uv1 = cam.project(a.origin_m + a.direction_m);
        seen(uv1);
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
    out.data.push_back({"l" + std::to_string(i) + ".dat", o.str()});
  }
  for (const auto& lb : s.labels) seen(cam.project(lb.at_m));
  return out;
}

// Layout: 2 × 2 panels on the left 81 % of the canvas, the legend in its own column at the right
// (keys drawn large there, never over the data), the title across the top. Title and subtitle
// lines are placed in pixels so that they fit any canvas height.
struct Layout {
  int width = 0, height = 0;
  double title_px = 22, line_px = 17;
  double top = 0;    // the title band, as a fraction of the height
  double key_w = 0;  // the legend column, as a fraction of the width
  double pw = 0, ph = 0;
  double margin_px_h = 75, margin_px_v = 60;  // room for tic labels and axis labels
};

Layout make_layout(const Scene& s, int width, int height) {
  Layout L;
  L.width = width;
  L.height = height;
  L.top = (L.title_px + 14 + L.line_px * double(s.subtitle.size()) + 12) / height;
  L.key_w = std::max(0.19, 215.0 / width);  // room for an 11-point key line
  L.pw = (1 - L.key_w) / 2;
  L.ph = (1 - L.top) / 2;
  return L;
}

std::string title_commands(const Scene& s, const Layout& L) {
  std::string g;
  g += "set encoding utf8\nset tics font ',9'\nset format '%g'\nset grid lc rgb '#e6e6e6'\n";
  g += "set label 1 " + io::gnuplot_quote(s.title) + " at screen 0.5," +
       num(1 - L.title_px / L.height) + " center font ',14' noenhanced\n";
  for (size_t k = 0; k < s.subtitle.size(); ++k)
    g += "set label " + std::to_string(2 + k) + " " + io::gnuplot_quote(s.subtitle[k]) +
         " at screen 0.5," + num(1 - (L.title_px + 18 + L.line_px * double(k)) / L.height) +
         " center font ',10' noenhanced\n";
  return g;
}

// Panel pi of kPanels: its frame, ranges and tics, its labels and the layers it shows.
std::string panel_commands(size_t pi, const Scene& s, const Layout& L, const Camera& cam,
                           const Vector3d& lo, const Vector3d& hi, const ProjectedLayers& proj) {
  const Panel& p = kPanels[pi];
  std::string g;
  const double ox = (pi % 2) * L.pw, oy = (pi < 2 ? L.ph : 0.0);
  g += "set origin " + num(ox) + "," + num(oy) + "\nset size " + num(L.pw) + "," + num(L.ph) + "\n";
  g += "set title " + io::gnuplot_quote(p.title) + " font ',11' noenhanced\n";
  g += "set size ratio -1\n";
  double hlo, hhi, vlo, vhi;
  if (p.h >= 0) {
    hlo = lo[p.h] * 1e3, hhi = hi[p.h] * 1e3, vlo = lo[p.v] * 1e3, vhi = hi[p.v] * 1e3;
  } else {
    hlo = proj.lo.x() * 1e3, hhi = proj.hi.x() * 1e3, vlo = proj.lo.y() * 1e3,
    vhi = proj.hi.y() * 1e3;
  }
  const double pad = 0.06 * std::max(hhi - hlo, vhi - vlo);
  hlo -= pad, hhi += pad, vlo -= pad, vhi += pad;
  g += "set xrange [" + num(hlo) + ":" + num(hhi) + "]\nset yrange [" + num(vlo) + ":" + num(vhi) +
       "]\n";
  if (p.h >= 0) {
    // Equal scale: the panel's pixels per mm decide the tic spacing, so labels never touch
    // (≥ 45 px apart horizontally, ≥ 26 px vertically: a 9-point label is ≤ 30 × 13 px).
    const double wpx = L.pw * L.width - L.margin_px_h, hpx = L.ph * L.height - L.margin_px_v - 30;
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
  return g;
}

// The legend column: NaN curves carrying only their key sample.
std::string legend_commands(const Scene& s, const Layout& L) {
  std::string g;
  g += "set origin " + num(1 - L.key_w) + ",0\nset size " + num(L.key_w) + "," + num(1 - L.top) +
       "\n";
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
  return g;
}

}  // namespace

void render_scene(const Scene& scene, const std::string& png_path, int width, int height) {
  Vector3d lo, hi;
  scene_box(scene, lo, hi);
  const Camera cam = make_camera(lo, hi);
  Scene s = scene;
  if (s.axis_triad) add_axis_triad(s, lo, hi);
  const ProjectedLayers proj = project_layers(s, cam);
  const Layout L = make_layout(s, width, height);
  std::string g = title_commands(s, L);
  g += "set multiplot\nunset key\n";
  for (size_t pi = 0; pi < kPanels.size(); ++pi) g += panel_commands(pi, s, L, cam, lo, hi, proj);
  g += legend_commands(s, L);
  g += "unset multiplot\n";
  io::render_png(png_path, g, proj.data, width, height);
}

}  // namespace foldhand::model::plot
