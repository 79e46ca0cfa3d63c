// `foldhand palm`: the palm fold table — servo angle → frame angles from the quasi-static
// equilibrium (model/palm/palm_equilibrium.hpp), tendon excursion and tension, servo torque.
// Pulses come from model/palm/servo_map.hpp, the mapping the firmware header uses too. A palm that
// does not fold (no palm servo) gets its one posture and the reason, exit 0: the hand is valid,
// and exit 2 is kept for bad input.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "cli/command.hpp"
#include "cli/hand_input.hpp"
#include "model/io/gnuplot.hpp"
#include "model/io/input_error.hpp"
#include "model/io/version.hpp"
#include "model/palm/palm_equilibrium.hpp"
#include "model/palm/palm_folds.hpp"
#include "model/palm/palm_table.hpp"
#include "model/palm/servo_map.hpp"
#include "model/util/angle.hpp"

namespace {

using namespace foldhand;

struct PalmOptions {
  std::string hand;
  int rows = 21;
  bool json = false;
  std::string plot;
};

// The fixed palm's one posture (every frame at rest; a side-0-only palm: all zero).
void run_fixed(const PalmOptions& o, const cli::HandInput& in, const std::string& why) {
  const model::Hand& h = in.hand;
  if (!o.plot.empty())
    throw InputError(in.source, 0, "palm.servo", why + "; there is no fold table to plot (--plot)");
  const model::PalmGeometry g = model::make_palm_geometry(h);
  const model::PalmState closed = model::closed_palm(g);
  const model::PalmEquilibrium eq = model::solve_palm_equilibrium(g, 0.0, &closed);
  if (o.json) {
    nlohmann::ordered_json j;
    j["version"] = kVersion;
    j["hand_file"] = in.source;
    j["hand_sha256"] = in.sha256;
    j["folds"] = false;
    j["reason"] = why;
    nlohmann::ordered_json row;
    row["servo_angle_deg"] = 0.0;
    row["tendon_release_mm"] = 0.0;
    row["frame_angles_deg"] = nlohmann::ordered_json::object();
    for (size_t k = 0; k < h.palm.frames.size(); ++k)
      row["frame_angles_deg"][h.palm.frames[k].name] = eq.state.frame_angles[k] * kRadToDeg;
    row["servo_torque_nm"] = 0.0;
    j["rows"] = nlohmann::ordered_json::array({row});
    cli::emit(j.dump(2) + "\n");
    return;
  }
  std::ostringstream out;
  char buf[256];
  out << "Palm of " << h.name << " (" << in.source << ", sha256 " << in.sha256.substr(0, 12)
      << "): " << why << ".\nIts one posture (abduction from the adducted pose):\n";
  for (size_t k = 0; k < h.palm.frames.size(); ++k) {
    std::snprintf(buf, sizeof buf, "  %-12s %8.2f deg%s\n", h.palm.frames[k].name.c_str(),
                  eq.state.frame_angles[k] * kRadToDeg,
                  h.palm.frames[k].side == 0 ? " (fixed)" : "");
    out << buf;
  }
  cli::emit(out.str());
}

void run(const PalmOptions& o) {
  const cli::HandInput in = cli::load_hand_input(o.hand);
  const model::Hand& h = in.hand;
  if (const std::string why = model::palm_fold_refusal(h); !why.empty())
    return run_fixed(o, in, why);
  const model::PalmTable table = model::palm_fold_table(h, o.rows);
  // A palm that folds has its servo (validate_hand refuses moving frames without one).
  const model::Servo* servo = &h.servos[static_cast<size_t>(h.servo_index(h.palm.servo))];
  // Row angles are release angles from the wound end (PalmTableRow::servo_angle_rad).
  const model::ServoMap map(*servo);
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
    j["folds"] = true;
    j["full_release_mm"] = table.full_release_m * 1e3;
    j["pulley_radius_mm"] = h.palm.pulley_radius_m * 1e3;
    j["max_servo_torque_nm"] = max_torque;
    j["servo_stall_torque_nm"] = servo->stall_torque_nm;
    j["servo_direction"] = servo->direction;
    j["wound_pulse_us"] = map.wound_pulse_us();
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    for (const auto& r : table.rows) {
      nlohmann::ordered_json row;
      row["servo_angle_deg"] = r.servo_angle_rad * kRadToDeg;
      row["pulse_us"] = map.pulse_at_release_us(r.servo_angle_rad);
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
  std::snprintf(buf, sizeof buf, "full release %.3f mm on a %.1f mm pulley\n",
                table.full_release_m * 1e3, h.palm.pulley_radius_m * 1e3);
  out << buf;
  std::snprintf(buf, sizeof buf,
                "servo angle from the wound (adducted) end; %s direction %+d: the wound end is "
                "pulse %.1f us\n",
                servo->name.c_str(), servo->direction, map.wound_pulse_us());
  out << buf;
  out << "\n";
  out << "servo[deg] pulse[us] release[mm]";
  for (const auto& f : h.palm.frames)
    if (f.side != 0)
      out << ' ' << std::string(std::max<size_t>(1, 10 - f.name.size()), ' ') << f.name;
  for (const auto& t : h.palm.tendons) out << "  T_" << t.name << "[N]";
  out << " torque[Nm]\n";
  for (const auto& r : table.rows) {
    std::snprintf(buf, sizeof buf, "%10.2f %9.1f %11.3f", r.servo_angle_rad * kRadToDeg,
                  map.pulse_at_release_us(r.servo_angle_rad), r.tendon_release_m * 1e3);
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

cli::Command reg("palm", 30, [](CLI::App& app) {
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
