// `foldhand palm`: the palm fold table — servo angle → frame angles from the quasi-static
// equilibrium (model/palm/palm_equilibrium.hpp), tendon excursion and tension, servo torque.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/command.hpp"
#include "cli/hand_input.hpp"
#include "model/io/gnuplot.hpp"
#include "model/io/version.hpp"
#include "model/palm/palm_table.hpp"

namespace {

using namespace foldhand;
constexpr double kRadToDeg = 180.0 / M_PI;

// Servo pulse for a palm-servo angle measured from the wound (adducted) end of its travel.
double pulse_us(const model::Servo& s, double angle) {
  const double f = s.travel_rad > 0 ? angle / s.travel_rad : 0.0;
  return s.direction >= 0 ? s.pulse_min_us + f * (s.pulse_max_us - s.pulse_min_us)
                          : s.pulse_max_us - f * (s.pulse_max_us - s.pulse_min_us);
}

struct PalmOptions {
  std::string hand;
  int rows = 21;
  bool json = false;
  std::string plot;
};

void run(const PalmOptions& o) {
  const cli::HandInput in = cli::load_hand_input(o.hand);
  const model::Hand& h = in.hand;
  const model::PalmTable table = model::palm_fold_table(h, o.rows);
  const int si = h.servo_index(h.palm.servo);
  const model::Servo* servo = si >= 0 ? &h.servos[static_cast<size_t>(si)] : nullptr;
  double max_torque = 0;
  for (const auto& r : table.rows) max_torque = std::max(max_torque, r.servo_torque_nm);

  if (!o.plot.empty()) {
    std::ostringstream dat;
    for (const auto& r : table.rows) {
      dat << r.servo_angle_rad * kRadToDeg;
      for (double a : r.frame_angles_rad) dat << ' ' << a * kRadToDeg;
      dat << ' ' << r.servo_torque_nm * 1e3 << '\n';
    }
    std::string script =
        "set title 'Palm fold table (quasi-static equilibrium)'\nset xlabel 'palm servo angle "
        "[deg]'\nset ylabel 'frame abduction [deg]'\nset y2label 'servo torque [N mm]'\nset "
        "y2tics\nset ytics nomirror\nset key left top\nset grid\nplot ";
    const size_t nf = h.palm.frames.size();
    for (size_t j = 0; j < nf; ++j) {
      if (h.palm.frames[j].side == 0) continue;
      script += "'palm.dat' using 1:" + std::to_string(j + 2) + " with linespoints title '" +
                h.palm.frames[j].name + "', ";
    }
    script += "'palm.dat' using 1:" + std::to_string(nf + 2) +
              " axes x1y2 with lines dashtype 2 lw 2 title 'servo torque'";
    io::render_png(o.plot, script, {{"palm.dat", dat.str()}});
  }

  if (o.json) {
    nlohmann::ordered_json j;
    j["version"] = kVersion;
    j["hand_file"] = in.source;
    j["hand_sha256"] = in.sha256;
    j["full_release_mm"] = table.full_release_m * 1e3;
    j["pulley_radius_mm"] = h.palm.pulley_radius_m * 1e3;
    j["max_servo_torque_nm"] = max_torque;
    if (servo) j["servo_stall_torque_nm"] = servo->stall_torque_nm;
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    for (const auto& r : table.rows) {
      nlohmann::ordered_json row;
      row["servo_angle_deg"] = r.servo_angle_rad * kRadToDeg;
      if (servo) row["pulse_us"] = pulse_us(*servo, r.servo_angle_rad);
      row["tendon_release_mm"] = r.tendon_release_m * 1e3;
      for (size_t k = 0; k < h.palm.frames.size(); ++k)
        row["frame_angles_deg"][h.palm.frames[k].name] = r.frame_angles_rad[k] * kRadToDeg;
      for (size_t t = 0; t < h.palm.tendons.size(); ++t)
        row["tendon_tension_n"][h.palm.tendons[t].name] = r.tendon_tension_n[t];
      row["servo_torque_nm"] = r.servo_torque_nm;
      rows.push_back(row);
    }
    j["rows"] = rows;
    cli::emit(j.dump(2) + "\n");
    return;
  }
  std::ostringstream out;
  char buf[256];
  out << "Palm fold table for " << h.name << " (" << in.source << ", sha256 "
      << in.sha256.substr(0, 12) << ")\n";
  std::snprintf(buf, sizeof buf, "full release %.3f mm on a %.1f mm pulley\n\n",
                table.full_release_m * 1e3, h.palm.pulley_radius_m * 1e3);
  out << buf << "servo[deg] pulse[us] release[mm]";
  for (const auto& f : h.palm.frames)
    if (f.side != 0)
      out << ' ' << std::string(std::max<size_t>(1, 10 - f.name.size()), ' ') << f.name;
  for (const auto& t : h.palm.tendons) out << "  T_" << t.name << "[N]";
  out << " torque[Nm]\n";
  for (const auto& r : table.rows) {
    std::snprintf(buf, sizeof buf, "%10.2f %9.1f %11.3f", r.servo_angle_rad * kRadToDeg,
                  servo ? pulse_us(*servo, r.servo_angle_rad) : NAN, r.tendon_release_m * 1e3);
    out << buf;
    for (size_t k = 0; k < h.palm.frames.size(); ++k) {
      if (h.palm.frames[k].side == 0) continue;
      std::snprintf(buf, sizeof buf, " %10.2f", r.frame_angles_rad[k] * kRadToDeg);
      out << buf;
    }
    for (size_t t = 0; t < h.palm.tendons.size(); ++t) {
      std::snprintf(buf, sizeof buf, " %*.3f", static_cast<int>(h.palm.tendons[t].name.size() + 6),
                    r.tendon_tension_n[t]);
      out << buf;
    }
    std::snprintf(buf, sizeof buf, " %10.4f\n", r.servo_torque_nm);
    out << buf;
  }
  if (servo) {
    std::snprintf(buf, sizeof buf,
                  "\nlargest servo torque %.4f N m; %s stall torque %.3f N m: %s\n", max_torque,
                  servo->name.c_str(), servo->stall_torque_nm,
                  max_torque <= servo->stall_torque_nm ? "within" : "EXCEEDED");
    out << buf;
  }
  cli::emit(out.str());
}

cli::Command reg(30, [](CLI::App& app) {
  auto opts = std::make_shared<PalmOptions>();
  auto* c = app.add_subcommand("palm",
                               "Palm fold table: servo angle -> frame angles, tendon "
                               "excursion and tension, servo torque");
  c->add_option("--hand", opts->hand, "Hand file (YAML); the built-in default when omitted");
  c->add_option("--rows", opts->rows, "Rows of the table (servo angles)")
      ->check(CLI::Range(2, 10000));
  c->add_flag("--json", opts->json, "JSON output");
  c->add_option("--plot", opts->plot, "Write a PNG plot of the table");
  c->callback([opts] { run(*opts); });
});

}  // namespace
