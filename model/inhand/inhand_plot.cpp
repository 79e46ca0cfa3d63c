#include "model/inhand/inhand_plot.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "model/io/gnuplot.hpp"
#include "model/io/number_text.hpp"
#include "model/util/angle.hpp"

namespace foldhand::model::inhand {
namespace {
constexpr const char* kColours[] = {"#0077bb", "#cc3311", "#009988",
                                    "#ee7733", "#33bbee", "#ee3377"};
constexpr const char* kFingers[kInHandFingers] = {"thumb", "index", "middle"};
}  // namespace

std::string inhand_series_label(const InHandObject& object, bool completed,
                                double lost_past_palm_fraction) {
  // Shortest round-trip numbers: 65 and 65.5 mm must not print alike.
  std::string s = io::number_text(object.diameter_m * 1e3) + " mm, " +
                  io::number_text(object.mass_kg * 1e3) + " g";
  char buf[96];
  if (!completed) {
    std::snprintf(buf, sizeof buf, " (lost past palm %.3f)", lost_past_palm_fraction);
    s += buf;
  }
  return s;
}

void plot_inhand(const std::vector<InHandPlotSeries>& series, const std::string& png_path,
                 const std::string& title) {
  // Columns: palm fraction, rotation [deg], translation [mm], F_n thumb/index/middle [N],
  // β thumb/index/middle [deg].
  std::vector<io::GnuplotData> data;
  std::vector<std::pair<std::string, std::string>> used;  // file, label
  std::vector<std::string> motion;  // the file the rotation and translation panels read
  for (const auto& s : series) {
    if (s.steps.empty()) continue;
    std::ostringstream d;
    d.precision(10);
    for (const InHandStep& st : s.steps) {
      d << st.palm_fraction << ' ' << st.rotation_rad * kRadToDeg << ' '
        << st.translation_norm_m * 1e3;
      for (const auto& f : st.fingers) d << ' ' << f.normal_force_n;
      for (const auto& f : st.fingers) d << ' ' << f.base_angle_rad * kRadToDeg;
      d << '\n';
    }
    const std::string name = "s" + std::to_string(used.size()) + ".dat";
    data.push_back({name, d.str()});
    used.push_back({name, s.label});
    motion.push_back(name);
    if (!s.path.empty()) {  // same columns 1–3: palm fraction, rotation, translation
      std::ostringstream p;
      p.precision(10);
      for (const InHandPathPoint& pt : s.path)
        p << pt.palm_fraction << ' ' << pt.rotation_rad * kRadToDeg << ' '
          << pt.translation_norm_m * 1e3 << '\n';
      motion.back() = "p" + std::to_string(used.size() - 1) + ".dat";
      data.push_back({motion.back(), p.str()});
    }
  }
  if (data.empty()) throw std::invalid_argument("plot_inhand: no run has a step to plot");
  auto colour = [](size_t k) { return std::string(kColours[k % std::size(kColours)]); };
  // One line per run (rotation, translation) or per run and finger (forces, bases: the finger's
  // dash pattern, the run's colour).
  auto per_run = [&](int column) {
    std::string p = "plot ";
    for (size_t k = 0; k < used.size(); ++k)
      p += (k ? ", " : "") + io::gnuplot_quote(motion[k]) + " using 1:" + std::to_string(column) +
           " with linespoints lw 2 pt 7 ps 0.6 lc rgb '" + colour(k) + "' title " +
           io::gnuplot_quote(used[k].second);
    return p + "\n";
  };
  // The fingers' dash patterns are named once, with the first run; the colours name the
  // runs in the panels above.
  auto per_finger = [&](int first_column) {
    std::string p = "plot ";
    for (size_t k = 0; k < used.size(); ++k)
      for (int i = 0; i < kInHandFingers; ++i)
        p += (k || i ? ", " : "") + io::gnuplot_quote(used[k].first) +
             " using 1:" + std::to_string(first_column + i) +
             " with linespoints lw 2 pt 7 ps 0.6 dt " + std::to_string(i + 1) + " lc rgb '" +
             colour(k) + "' " +
             (k ? std::string("notitle") : "title " + io::gnuplot_quote(kFingers[i]));
    return p + "\n";
  };
  // Plain text labels: hand names may hold _ ^ { } @, which enhanced mode would typeset.
  std::string gp = "set termoption noenhanced\n";
  gp += "set multiplot layout 2,2 title " + io::gnuplot_quote(title) + "\n";
  gp += "set grid\nset key left top font ',8'\nset xlabel 'palm travel (servo fraction)'\n";
  gp += "set xrange [0:1]\n";
  gp += "set title 'Object rotation about z (Eq. 12)'\nset ylabel 'rotation [deg]'\n" + per_run(2);
  gp += "set title 'Object translation'\nset ylabel '|Δ centre| [mm]'\n" + per_run(3);
  gp += "set key below horizontal font ',9'\n";
  gp += "set title 'Contact normal forces'\nset ylabel 'F_n [N]'\n" + per_finger(4);
  gp += "set title 'Compliant base angles'\nset ylabel 'β [deg]'\n" + per_finger(7);
  gp += "unset multiplot\n";
  io::render_png(png_path, gp, data, 1200, 900);
}

}  // namespace foldhand::model::inhand
