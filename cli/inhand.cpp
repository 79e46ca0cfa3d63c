// `foldhand inhand`: quasi-static in-hand rotation of a sphere by thumb, index and middle while
// the palm opens (Sec. III.C, Eq. 10–12; model/inhand/README.md). Object size and mass in mm and
// g at this edge; SI inside.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "cli/command.hpp"
#include "cli/hand_input.hpp"
#include "model/inhand/inhand_applicability.hpp"
#include "model/inhand/inhand_plot.hpp"
#include "model/inhand/inhand_simulation.hpp"
#include "model/io/input_error.hpp"
#include "model/io/text_format.hpp"
#include "model/io/version.hpp"

namespace {

using namespace foldhand;
namespace ih = foldhand::model::inhand;
constexpr double kRadToDeg = 180.0 / M_PI;
const char* const names[ih::kInHandFingers] = {"thumb", "index", "middle"};

struct InHandCliOptions {
  double diameter_mm = 0;
  double mass_g = 0;
  int steps = 10;
  std::string hand;
  bool json = false;
  bool held_fingers = false;
  std::string out;
  std::string plot;
};

nlohmann::ordered_json vec_json(const Eigen::Vector3d& v, double scale) {
  return nlohmann::ordered_json::array({v.x() * scale, v.y() * scale, v.z() * scale});
}

// The --json document: the run's figures, the model's parameters and every recorded step.
nlohmann::ordered_json result_json(const InHandCliOptions& o, const cli::HandInput& in,
                                   const ih::InHandOptions& opt, const ih::InHandResult& r) {
  const model::Hand& h = in.hand;
  nlohmann::ordered_json j;
  j["version"] = kVersion;
  j["hand_file"] = in.source;
  j["hand_sha256"] = in.sha256;
  j["diameter_mm"] = o.diameter_mm;
  j["mass_g"] = o.mass_g;
  j["steps_requested"] = o.steps;
  j["completed"] = r.completed;
  if (!r.completed) {
    j["lost_reason"] = r.lost_reason;
    j["lost_past_palm_fraction"] = r.lost_past_palm_fraction;
  }
  j["snaps"] = r.snaps;
  j["rotation_deg"] = r.rotation_rad * kRadToDeg;
  j["translation_mm"] = r.translation_norm_m * 1e3;
  j["translation_vector_mm"] = vec_json(r.translation_m, 1e3);
  j["thumb_force_setpoint_n"] = h.control.thumb_force_setpoint_n;
  j["friction_mu"] = h.contact.friction_mu;
  j["model"] = {{"skin_normal_stiffness_n_per_m", opt.skin_normal_stiffness_n_per_m},
                {"skin_shear_ratio", opt.skin_shear_ratio},
                {"base_stop_stiffness_nm_per_rad", opt.base_stop_stiffness_nm_per_rad},
                {"sensor_sensitivity_us_per_n", opt.sensor_sensitivity_us_per_n},
                {"passive_fingers", opt.passive_fingers},
                {"substeps", opt.substeps},
                {"pd_periods", opt.pd_periods},
                {"grasp_periods", opt.grasp_periods},
                {"gravity_direction", vec_json(opt.gravity_direction, 1.0)},
                {"residual_tolerance_n", opt.residual_tolerance_n}};
  j["grasp_center_mm"] = vec_json(r.grasp.center_m, 1e3);
  j["max_residual_n"] = r.max_residual_n;
  j["solves"] = r.solves;
  nlohmann::ordered_json steps = nlohmann::ordered_json::array();
  for (const auto& s : r.steps) {
    nlohmann::ordered_json js;
    js["step"] = s.step;
    js["palm_fraction"] = s.palm_fraction;
    js["palm_servo_deg"] = s.palm_servo_rad * kRadToDeg;
    js["thumb_frame_deg"] = s.thumb_frame_rad * kRadToDeg;
    js["index_frame_deg"] = s.index_frame_rad * kRadToDeg;
    js["rotation_deg"] = s.rotation_rad * kRadToDeg;
    js["translation_mm"] = s.translation_norm_m * 1e3;
    js["translation_vector_mm"] = vec_json(s.translation_m, 1e3);
    for (int i = 0; i < ih::kInHandFingers; ++i) {
      const auto& f = s.fingers[i];
      js["contact_forces_n"][names[i]] = vec_json(f.force_n, 1.0);
      js["normal_force_n"][names[i]] = f.normal_force_n;
      js["tangential_force_n"][names[i]] = f.tangential_force_n;
      js["sliding"][names[i]] = f.sliding;
      js["base_angle_deg"][names[i]] = f.base_angle_rad * kRadToDeg;
      auto& ja = js["joint_angles_deg"][names[i]];
      ja = nlohmann::ordered_json::array();
      for (int k = 0; k < static_cast<int>(h.fingers[static_cast<size_t>(i)].phalanges.size()); ++k)
        ja.push_back(f.joint_angles_rad[static_cast<size_t>(k)] * kRadToDeg);
      js["tendon_tension_n"][names[i]] = f.tendon_tension_n;
      js["contact_point_mm"][names[i]] = vec_json(f.contact_point_m, 1e3);
    }
    js["thumb_command"] = s.thumb_command_rad * kRadToDeg;
    js["thumb_command_unit"] = "deg";
    js["thumb_sensed_force_n"] = s.thumb_sensed_force_n;
    js["force_held"] = s.force_held;
    js["residual_n"] = s.residual_n;
    js["max_cone_ratio"] = s.max_cone_ratio;
    steps.push_back(js);
  }
  j["steps"] = steps;
  return j;
}

void run(const InHandCliOptions& o) {
  // Option checks first: an error names the option and nothing is written.
  if (!(o.diameter_mm > 0) || !std::isfinite(o.diameter_mm))
    throw InputError("", 0, "--diameter-mm", "object diameter must be a number > 0");
  if (!(o.mass_g > 0) || !std::isfinite(o.mass_g))
    throw InputError("", 0, "--mass-g", "object mass must be a number > 0");
  if (o.steps < 1) throw InputError("", 0, "--steps", "at least 1 palm step");
  const cli::HandInput in = cli::load_hand_input(o.hand);
  const model::Hand& h = in.hand;
  if (const std::string why = ih::inhand_not_applicable(h); !why.empty())
    throw InputError(in.source, 0, "fingers", "in-hand rotation is not applicable: " + why);
  ih::InHandOptions opt;
  opt.steps = o.steps;
  opt.passive_fingers = !o.held_fingers;
  const ih::InHandObject obj{o.diameter_mm * 1e-3, o.mass_g * 1e-3};
  ih::InHandOutcome outcome;
  try {
    outcome = ih::run_inhand(h, obj, opt);
  } catch (const std::invalid_argument& e) {  // an object or option the model refuses
    throw InputError("", 0, "--diameter-mm", e.what());
  }
  // No grasp of this sphere on this hand: exit 2 with the search's counts, criterion by
  // criterion, and how each candidate tried in stage G lost the object; nothing is written. It
  // names the hand, not an option: every option was valid.
  if (!outcome.grasped()) throw InputError(in.source + ": " + outcome.no_grasp.message());
  const ih::InHandResult& r = *outcome.result;
  if (r.steps.empty())  // lost while lifting (stage G): the weight is beyond the grasp
    throw InputError("", 0, "--mass-g",
                     "the fingertip grasp cannot hold this object at the thumb force setpoint (" +
                         r.lost_reason + ")");
  // The plot first: if gnuplot fails, the command fails before any output is written.
  if (!o.plot.empty())
    ih::plot_inhand(
        {{ih::inhand_series_label(obj, r.completed, r.lost_past_palm_fraction), r.steps, r.path}},
        o.plot, "In-hand rotation, " + h.name);

  if (o.json) {
    cli::emit(result_json(o, in, opt, r).dump(2) + "\n", o.out);
    return;
  }

  std::ostringstream out;
  char buf[512];
  out << "In-hand rotation, Omega = {thumb, index, middle}, " << h.name << " (" << in.source
      << ", sha256 " << in.sha256.substr(0, 12) << ")\n";
  std::snprintf(
      buf, sizeof buf, "sphere %.1f mm, %.1f g; thumb setpoint %.3f N; mu %.2f; %d palm steps\n\n",
      o.diameter_mm, o.mass_g, h.control.thumb_force_setpoint_n, h.contact.friction_mu, o.steps);
  out << buf;
  out << "step palm  rot[deg] trans[mm]  F_thumb  F_index F_middle [N]  slip  thumb[deg] "
         "sensed[N] residual[N]\n";
  for (const auto& s : r.steps) {
    std::string slip;
    for (int i = 0; i < ih::kInHandFingers; ++i) slip += s.fingers[i].sliding ? names[i][0] : '-';
    std::snprintf(
        buf, sizeof buf, "%4d %4.2f %9.2f %9.2f %8.3f %8.3f %8.3f      %5s %10.2f %9.3f %11.2e\n",
        s.step, s.palm_fraction, s.rotation_rad * kRadToDeg, s.translation_norm_m * 1e3,
        s.fingers[0].force_n.norm(), s.fingers[1].force_n.norm(), s.fingers[2].force_n.norm(),
        slip.c_str(), s.thumb_command_rad * kRadToDeg, s.thumb_sensed_force_n, s.residual_n);
    out << buf;
  }
  out << io::fmt("\nfinal rotation %.2f deg, translation %.2f mm", r.rotation_rad * kRadToDeg,
                 r.translation_norm_m * 1e3);
  if (!r.completed)
    out << io::fmt(" at palm fraction %.2f (grasp lost past %.3f: ", r.steps.back().palm_fraction,
                   r.lost_past_palm_fraction)
        << r.lost_reason << ")";
  out << "\n";
  cli::emit(out.str(), o.out);
}

cli::Command reg("inhand", 75, [](CLI::App& app) {
  auto opts = std::make_shared<InHandCliOptions>();
  auto* c = app.add_subcommand("inhand",
                               "In-hand rotation of a sphere by thumb, index and middle while the "
                               "palm opens (Sec. III.C, Table III)");
  c->add_option("--diameter-mm", opts->diameter_mm, "Sphere diameter (mm)")->required();
  c->add_option("--mass-g", opts->mass_g, "Sphere mass (g)")->required();
  c->add_option("--steps", opts->steps, "Palm steps from adducted to abducted");
  c->add_option("--hand", opts->hand, "Hand file (YAML); the built-in default when omitted");
  c->add_flag("--json", opts->json, "JSON output");
  c->add_flag("--held-fingers", opts->held_fingers,
              "Hold index and middle at their grasp flexion (joints fixed) instead of letting "
              "them comply as underactuated fingers at a fixed tendon length");
  c->add_option("--out", opts->out, "Write the output to this file (atomically)");
  c->add_option("--plot", opts->plot,
                "Also draw rotation, translation, contact forces and base angles against the "
                "palm's travel into this PNG (gnuplot)");
  c->callback([opts] { run(*opts); });
});

}  // namespace
