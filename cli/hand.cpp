// `foldhand hand show|validate|default`: inspect, check and start hand description files.
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <memory>
#include <string>

#include "cli/command.hpp"
#include "model/hand/default_hand.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/hand/spring_rate.hpp"
#include "model/io/text_format.hpp"
#include "model/io/version.hpp"
#include "model/palm/palm_folds.hpp"
#include "model/util/angle.hpp"

namespace {

using namespace foldhand::model;
using foldhand::kRadToDeg;
using foldhand::io::fmt;

std::string spring_text(const TorsionSpring& s) {
  std::string t = fmt("%.4g N·mm/rad, unloaded at %.4g deg", s.rate_nm_per_rad * 1e3,
                      s.unloaded_angle_rad * kRadToDeg);
  if (s.geometry) {
    const auto& g = *s.geometry;
    t += fmt(" (from wire %.4g × OD %.4g mm × %.4g coils × %.4g deg, %s)", g.wire_diameter_m * 1e3,
             g.outer_diameter_m * 1e3, g.total_coils, g.free_leg_angle_rad * kRadToDeg,
             wire_material_name(g.material));
  } else {
    t += " (given by rate)";
  }
  return t;
}

std::string summary(const Hand& h, const std::string& source) {
  std::string o;
  o += "hand: " + h.name + "\n";
  o += "source: " + source + "\n";
  o += "sha256: " + canonical_hand_sha256(h) + " (canonical YAML)\n";
  o += std::string("foldhand: ") + foldhand::kVersion + "\n\n";

  const Palm& p = h.palm;
  if (const std::string why = foldhand::model::palm_fold_refusal(h); !why.empty())
    o += "palm: fixed (" + why + ")\n";
  else
    o += fmt("palm: l1 %.4g mm, d %.4g mm, b %.4g mm, pulley %.4g mm, servo %s\n",
             p.hole_radius_l1_m * 1e3, p.layer_offset_d_m * 1e3, p.plate_thickness_b_m * 1e3,
             p.pulley_radius_m * 1e3, p.servo.c_str());
  o += fmt("  %-10s %4s %5s %16s %10s\n", "frame", "side", "layer", "abduction deg", "hole deg");
  for (const auto& f : p.frames)
    o += fmt("  %-10s %+4d %+5d %7.4g .. %-6.4g %10.4g\n", f.name.c_str(), f.side, f.layer,
             f.abduction_min_rad * kRadToDeg, f.abduction_max_rad * kRadToDeg,
             f.hole_angle_rad * kRadToDeg);
  for (const auto& s : p.springs)
    o += "  spring " + s.inner + " -> " + s.outer + ": " + spring_text(s.spring) + "\n";
  for (const auto& t : p.tendons) {
    std::string r;
    for (const auto& x : t.route) r += (r.empty() ? "" : " -> ") + x;
    o += "  tendon " + t.name + ": " + r + "\n";
  }

  o += fmt("\nfingers: %zu\n", h.fingers.size());
  for (const auto& f : h.fingers) {
    o += fmt("  %s on frame %s, servo %s, sensor %s, pulley %.4g mm\n", f.name.c_str(),
             f.frame.c_str(), f.servo.c_str(), f.sensor.empty() ? "(none)" : f.sensor.c_str(),
             f.tendon_pulley_radius_m * 1e3);
    o += fmt("    mount (%.4g, %.4g, %.4g) mm, rpy (%.4g, %.4g, %.4g) deg\n",
             f.mount.position_m.x() * 1e3, f.mount.position_m.y() * 1e3,
             f.mount.position_m.z() * 1e3, f.mount.rpy_rad.x() * kRadToDeg,
             f.mount.rpy_rad.y() * kRadToDeg, f.mount.rpy_rad.z() * kRadToDeg);
    o += fmt("    base axis (%.4g, %.4g, %.4g), range %.4g .. %.4g deg, spring ", f.base.axis.x(),
             f.base.axis.y(), f.base.axis.z(), f.base.min_rad * kRadToDeg,
             f.base.max_rad * kRadToDeg) +
         spring_text(f.base.spring) + "\n";
    for (size_t j = 0; j < f.phalanges.size(); ++j) {
      const Phalanx& q = f.phalanges[j];
      o +=
          fmt("    phalanx %zu: length %.4g mm, thickness %.4g mm, width %.4g mm, joint %.4g .. "
              "%.4g deg, contact at %.3g, moment arm %.4g mm, dorsal %.4g N/mm\n",
              j + 1, q.length_m * 1e3, q.thickness_m * 1e3, q.width_m * 1e3,
              q.joint_min_rad * kRadToDeg, q.joint_max_rad * kRadToDeg, q.contact_at,
              q.tendon_moment_arm_m * 1e3, q.dorsal.rate_n_per_m * 1e-3);
    }
  }

  o += fmt("\nservos: %zu\n", h.servos.size());
  for (const auto& s : h.servos)
    o +=
        fmt("  %-14s %-14s ch %d, pulse %g/%g/%g us of %g, travel %.4g deg, dir %+d, stall "
            "%.4g N·mm\n",
            s.name.c_str(), s.model.c_str(), s.channel, s.pulse_min_us, s.pulse_neutral_us,
            s.pulse_max_us, s.period_us, s.travel_rad * kRadToDeg, s.direction,
            s.stall_torque_nm * 1e3);
  o += fmt("\nsensors: %zu\n", h.sensors.size());
  for (const auto& s : h.sensors)
    o +=
        fmt("  %-12s on %-8s %s, full scale %.4g N, V_ref %g V, R_F %g ohm, %d-bit ADC at %g V\n",
            s.name.c_str(), s.finger.c_str(), s.model.c_str(), s.full_scale_n, s.front_end.v_ref_v,
            s.front_end.feedback_resistance_ohm, s.front_end.adc_bits, s.front_end.adc_reference_v);
  o += fmt("\ncontact: friction mu %.3g\n", h.contact.friction_mu);
  const Control& c = h.control;
  o +=
      fmt("control: thumb setpoint %.4g N, kp %.4g deg/N, kd %.4g deg·s/N, loop %.4g ms, clamp "
          "%.4g deg, max fingertip %.4g N, max tendon %.4g N\n",
          c.thumb_force_setpoint_n, c.kp_deg_per_n, c.kd_deg_s_per_n, c.loop_period_s * 1e3,
          c.output_clamp_deg, c.max_fingertip_force_n, c.max_tendon_tension_n);
  o += fmt("envelope: %.4g × %.4g × %.4g mm\n", h.envelope.length_m * 1e3, h.envelope.width_m * 1e3,
           h.envelope.thickness_m * 1e3);
  return o;
}

foldhand::cli::Command reg("hand", 20, [](CLI::App& app) {
  auto* hand = app.add_subcommand("hand", "Show, validate or write hand description files");
  hand->require_subcommand(1);

  struct ShowOpts {
    std::string file;
    bool json = false;
  };
  auto show_opts = std::make_shared<ShowOpts>();
  auto* show = hand->add_subcommand("show", "Summarise a hand file (the built-in hand if omitted)");
  show->add_option("FILE", show_opts->file, "Hand file (YAML)");
  show->add_flag("--json", show_opts->json, "Print the hand as JSON");
  show->callback([show_opts] {
    const bool builtin = show_opts->file.empty();
    const Hand h = builtin ? default_hand() : load_hand_file(show_opts->file);
    foldhand::cli::emit(show_opts->json
                            ? hand_to_json(h)
                            : summary(h, builtin ? "built-in default" : show_opts->file));
  });

  auto validate_file = std::make_shared<std::string>();
  auto* validate =
      hand->add_subcommand("validate", "Check a hand file; errors name file:line and key");
  validate->add_option("FILE", *validate_file, "Hand file (YAML)")->required();
  validate->callback([validate_file] {
    const Hand h = load_hand_file(*validate_file);
    foldhand::cli::emit(*validate_file + ": ok (sha256 " + canonical_hand_sha256(h) + ")\n");
  });

  auto out = std::make_shared<std::string>();
  auto* def = hand->add_subcommand("default", "Write the built-in hand (the paper's) as YAML");
  def->add_option("--out", *out, "Output file (written atomically; default stdout)");
  def->callback([out] { foldhand::cli::emit(hand_to_yaml(default_hand()), *out); });
});

}  // namespace
