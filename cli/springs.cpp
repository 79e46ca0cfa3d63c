// `foldhand springs torsion|extension`: analyse a spring given by its wire geometry (rate, stress
// with Wahl factors, margin against the allowable), invert the rate formula for coils or wire, or
// propose manufacturable springs for a target rate within a space (optimize/springs/tuner.hpp).
// Options are in mm, degrees, N·mm/rad and N/mm; everything is converted to SI once, here.
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>

#include "cli/command.hpp"
#include "model/hand/spring_rate.hpp"
#include "model/io/input_error.hpp"
#include "model/io/text_format.hpp"
#include "model/io/version.hpp"
#include "model/util/angle.hpp"
#include "optimize/springs/spring_json.hpp"
#include "optimize/springs/tuner.hpp"

namespace {

namespace sp = foldhand::optimize::springs;
using foldhand::InputError;
using foldhand::kDeg;
using foldhand::io::fmt;

// An option that may be absent: CLI11 fills `value`, `given()` says whether the user wrote it.
struct Opt {
  double value = 0;
  CLI::Option* opt = nullptr;
  bool given() const { return opt && opt->count() > 0; }
};

void require_finite(const Opt& o, const char* name) {
  if (o.given() && !std::isfinite(o.value))
    throw InputError("command line", 0, name, "must be a finite number");
}

void require_min_index(double min_index) {
  if (!std::isfinite(min_index) || min_index <= 1)
    throw InputError("command line", 0, "--min-index",
                     "must be a number above 1 (C = 1 has no bore; the default is 4)");
}

void require_given(const Opt& o, const char* name, const std::string& why) {
  if (!o.given()) throw InputError("command line", 0, name, "is required " + why);
}

// Options shared by both spring kinds.
struct Common {
  std::string material = "music_wire";
  bool json = false;
  std::string out;
  int top = 5;
  double od_step_mm = 0.1;
  double coil_step = 0.25;
  double min_coils = 1.0;
  double min_index = 4.0;
  double max_index = 16.0;
  double rate_tolerance_pct = 0.0;
  std::vector<double> wires_mm;
};

void add_common(CLI::App* c, Common& o) {
  c->add_option("--material", o.material, "Wire material: music_wire (ASTM A228) | stainless_302")
      ->capture_default_str();
  c->add_flag("--json", o.json, "Print JSON instead of text");
  c->add_option("--out", o.out, "Write the output to this file (atomically) instead of stdout");
  c->add_option("--top", o.top, "Tuner: number of proposals to print")->capture_default_str();
  c->add_option("--od-step-mm", o.od_step_mm, "Tuner: outer-diameter grid step (mm)")
      ->capture_default_str();
  c->add_option("--coil-step", o.coil_step, "Tuner: coil-count grid step")->capture_default_str();
  c->add_option("--min-coils", o.min_coils, "Tuner: smallest coil count")->capture_default_str();
  c->add_option("--min-index", o.min_index,
                "Smallest spring index C = D/d: the tuner's floor, and an analysed spring below "
                "it is refused (default 4, Shigley §10-2 / SMI; never below 1)")
      ->capture_default_str();
  c->add_option("--max-index", o.max_index, "Tuner: largest spring index C = D/d")
      ->capture_default_str();
  c->add_option("--rate-tolerance-pct", o.rate_tolerance_pct,
                "Tuner: rate errors within the same band of this width rank by stress margin "
                "(0: by rate error alone)")
      ->capture_default_str();
  c->add_option("--wires-mm", o.wires_mm,
                "Tuner: wire diameters to try (mm; default the standard 0.10–2.00 mm table)")
      ->delimiter(',');
}

sp::GridOptions grid_from(const Common& o) {
  auto pos = [](double v, const char* key) {
    if (!std::isfinite(v) || v <= 0) throw InputError("command line", 0, key, "must be > 0");
  };
  pos(o.od_step_mm, "--od-step-mm");
  pos(o.coil_step, "--coil-step");
  pos(o.min_coils, "--min-coils");
  pos(o.min_index, "--min-index");
  pos(o.max_index, "--max-index");
  if (o.max_index < o.min_index)
    throw InputError("command line", 0, "--max-index", "must be ≥ --min-index");
  if (!std::isfinite(o.rate_tolerance_pct) || o.rate_tolerance_pct < 0)
    throw InputError("command line", 0, "--rate-tolerance-pct", "must be ≥ 0");
  if (o.top < 1) throw InputError("command line", 0, "--top", "must be ≥ 1");
  sp::GridOptions g;
  g.od_step_m = o.od_step_mm * 1e-3;
  g.coil_step = o.coil_step;
  g.min_coils = o.min_coils;
  g.min_index = o.min_index;
  g.max_index = o.max_index;
  g.rate_tolerance = o.rate_tolerance_pct / 100.0;
  for (double w : o.wires_mm) {
    pos(w, "--wires-mm");
    g.wires_m.push_back(w * 1e-3);
  }
  return g;
}

void print(const Common& o, const nlohmann::json& j, const std::string& text) {
  if (o.json) {
    nlohmann::json out = j;
    out["tool_version"] = foldhand::kVersion;
    foldhand::cli::emit(out.dump(2) + "\n", o.out);
  } else {
    foldhand::cli::emit(text, o.out);
  }
}

// --- torsion ---------------------------------------------------------------------------------

struct TorsionOpts {
  Common common;
  Opt wire, od, coils, target, max_od, max_coils, arbor, max_body_length;
  double leg1_mm = 0, leg2_mm = 0, deflection_deg = 0, preload_deg = 0;
  std::string rate_model = "ideal";
};

std::string torsion_text(const sp::TorsionSpringDesign& s, const sp::TorsionAnalysis& a) {
  std::string t;
  t += "torsion spring " + fmt("%.3g", s.wire_diameter_m * 1e3) + " x " +
       fmt("%.4g", s.outer_diameter_m * 1e3) + " mm x " + fmt("%.4g", s.body_coils) + " coils, " +
       foldhand::model::wire_material_name(s.material) + "\n";
  t += "  mean diameter D      " + fmt("%.4g mm", s.mean_diameter_m() * 1e3) + ", index C " +
       fmt("%.3f", a.spring_index) + "\n";
  t += "  rate (ideal)         " + fmt("%.4g N·mm/rad", a.rates.ideal_nm_per_rad * 1e3) + "\n";
  t += "  rate (Shigley)       " + fmt("%.4g N·mm/rad", a.rates.shigley_nm_per_rad * 1e3) + " (" +
       fmt("%.4g N·mm/turn", a.rates.shigley_nm_per_turn * 1e3) + ", Na " +
       fmt("%.4g", a.rates.active_coils) + ")\n";
  t += "  deflection           " + fmt("%.4g deg", a.deflection_rad / kDeg) + " -> moment " +
       fmt("%.4g N·mm", a.moment_nm * 1e3) + " (" + sp::rate_model_name(a.rate_model) + " rate)\n";
  t += "  Wahl K_i             " + fmt("%.4f", a.wahl_ki) + "\n";
  t += "  bending stress       " + fmt("%.4g MPa", a.stress_pa * 1e-6) + "\n";
  t += "  allowable            " + fmt("%.4g MPa", a.allowable_pa * 1e-6) + " = " +
       fmt("%.2f", a.allowable_fraction) + " x S_ut " +
       fmt("%.4g MPa", a.tensile_strength_pa * 1e-6) + "\n";
  t += "  stress margin        " + fmt("%.1f %%", a.stress_margin * 100) +
       (a.within_allowable() ? "" : "  ** OVER THE ALLOWABLE **") + "; max deflection " +
       fmt("%.4g deg", a.max_deflection_rad / kDeg) + "\n";
  t += "  wound mean diameter  " + fmt("%.4g mm", a.wound_mean_diameter_m * 1e3) + ", inner " +
       fmt("%.4g mm", a.wound_inner_diameter_m * 1e3) + ", body length " +
       fmt("%.4g mm", a.wound_body_length_m * 1e3) + "\n";
  if (a.arbor_diameter_m)
    t += "  arbor " + fmt("%.4g mm", *a.arbor_diameter_m * 1e3) + ": clearance " +
         fmt("%.4g mm", *a.arbor_clearance_m * 1e3) + (a.fits_arbor ? "" : "  ** BINDS **") + "\n";
  return t;
}

// The tuner's envelope, torsion and extension alike: the largest outer diameter and coil count.
template <typename Opts, typename Space>
void set_envelope(const Opts& o, Space& space) {
  space.max_outer_diameter_m = o.max_od.value * 1e-3;
  space.max_coils = o.max_coils.value;
  if (!(space.max_outer_diameter_m > 0))
    throw InputError("command line", 0, "--max-od-mm", "must be > 0");
  if (!(space.max_coils > 0)) throw InputError("command line", 0, "--max-coils", "must be > 0");
}

void check_torsion_inputs(const TorsionOpts& o) {
  for (auto [opt, name] : {std::pair{&o.wire, "--wire-mm"},
                           {&o.od, "--od-mm"},
                           {&o.coils, "--coils"},
                           {&o.target, "--target-nmm-per-rad"},
                           {&o.max_od, "--max-od-mm"},
                           {&o.max_coils, "--max-coils"},
                           {&o.arbor, "--arbor-mm"},
                           {&o.max_body_length, "--max-body-length-mm"}})
    require_finite(*opt, name);
  if (!std::isfinite(o.deflection_deg))
    throw InputError("command line", 0, "--deflection-deg", "must be finite");
  if (!std::isfinite(o.preload_deg))
    throw InputError("command line", 0, "--preload-deg", "must be finite");
  if (o.arbor.given() && o.arbor.value <= 0)
    throw InputError("command line", 0, "--arbor-mm", "must be > 0");
}

// The tuner's design space from the options: the envelope, legs, working deflection, arbor,
// body length, material, rate model and the standard-size grid.
sp::TorsionSpace torsion_space(const TorsionOpts& o, double leg1, double leg2, double theta,
                               std::optional<double> arbor,
                               const foldhand::model::WireMaterial& mat, sp::RateModel rm) {
  sp::TorsionSpace space;
  set_envelope(o, space);
  if (leg1 < 0) throw InputError("command line", 0, "--leg1-mm", "must be ≥ 0");
  if (leg2 < 0) throw InputError("command line", 0, "--leg2-mm", "must be ≥ 0");
  space.leg1_m = leg1;
  space.leg2_m = leg2;
  space.working_deflection_rad = theta;
  space.arbor_diameter_m = arbor;
  if (o.max_body_length.given()) {
    if (!(o.max_body_length.value > 0))
      throw InputError("command line", 0, "--max-body-length-mm", "must be > 0");
    space.max_body_length_m = o.max_body_length.value * 1e-3;
  }
  space.material = mat;
  space.rate_model = rm;
  space.grid = grid_from(o.common);
  if (space.grid.min_coils > space.max_coils)
    throw InputError("command line", 0, "--min-coils", "must be ≤ --max-coils");
  return space;
}

// The tuner's proposals as a text table.
std::string torsion_proposals_text(const TorsionOpts& o, const sp::TorsionSpace& space,
                                   const sp::TorsionSearch& r) {
  std::string t = "target " + fmt("%.4g N·mm/rad", o.target.value) + " (" +
                  sp::rate_model_name(space.rate_model) + " rate), " + std::to_string(r.feasible) +
                  " of " + std::to_string(r.considered) + " candidates feasible\n";
  t += "  #  wire_mm   od_mm  coils  rate_nmm/rad  err_%   stress_MPa  margin_%\n";
  int i = 1;
  for (const auto& p : r.proposals) {
    t += fmt("%3d  %6.2f  %6.2f  %5.2f  %12.4g  %+6.2f  %10.4g  %8.1f\n", i++,
             p.design.wire_diameter_m * 1e3, p.design.outer_diameter_m * 1e3, p.design.body_coils,
             p.rate_nm_per_rad * 1e3, p.rate_error * 100, p.analysis.stress_pa * 1e-6,
             p.analysis.stress_margin * 100);
  }
  return t;
}

void run_torsion(TorsionOpts& o) {
  const auto mat = sp::parse_wire_material(o.common.material, "--material");
  const auto rm = sp::parse_rate_model(o.rate_model, "--rate-model");
  check_torsion_inputs(o);
  // The preload is the wind-up already present at the assembled position; the working deflection
  // adds to it in the winding sense.
  const double theta = (std::abs(o.preload_deg) + std::abs(o.deflection_deg)) * kDeg;
  std::optional<double> arbor;
  if (o.arbor.given()) arbor = o.arbor.value * 1e-3;
  const sp::TorsionKeys keys{"--wire-mm", "--od-mm", "--coils", "--leg1-mm", "--leg2-mm"};
  const double leg1 = o.leg1_mm * 1e-3, leg2 = o.leg2_mm * 1e-3;

  // Springs that cannot be wound are refused before any number is printed (torsion.hpp,
  // kMinSpringIndex): below the minimum index the Wahl factor, stress and safe deflection lose
  // their meaning (negative at C < 1).
  require_min_index(o.common.min_index);
  auto analyse = [&](const sp::TorsionSpringDesign& s, nlohmann::json extra, std::string head) {
    sp::validate(s, keys, o.common.min_index);
    const auto a = sp::analyse_torsion(s, theta, rm, arbor);
    nlohmann::json j = sp::to_json(s, a);
    for (auto& [k, v] : extra.items()) j[k] = v;
    print(o.common, j, head + torsion_text(s, a));
  };

  if (!o.target.given()) {
    require_given(o.wire, "--wire-mm", "to analyse a spring (or give --target-nmm-per-rad)");
    require_given(o.od, "--od-mm", "to analyse a spring");
    require_given(o.coils, "--coils", "to analyse a spring");
    sp::TorsionSpringDesign s{
        o.wire.value * 1e-3, o.od.value * 1e-3, o.coils.value, leg1, leg2, mat};
    analyse(s, {{"mode", "analyse"}}, "");
    return;
  }
  const double target = o.target.value * 1e-3;  // N·mm/rad -> N·m/rad
  if (!(target > 0)) throw InputError("command line", 0, "--target-nmm-per-rad", "must be > 0");
  const int geom = o.wire.given() + o.od.given() + o.coils.given();
  if (geom == 2 && !o.coils.given()) {
    sp::TorsionSpringDesign s0{o.wire.value * 1e-3, o.od.value * 1e-3, 1.0, leg1, leg2, mat};
    sp::validate(s0, keys, o.common.min_index);
    const double n = sp::torsion_coils_for_rate(s0.wire_diameter_m, s0.outer_diameter_m, target,
                                                mat, rm, leg1, leg2, "--target-nmm-per-rad");
    sp::TorsionSpringDesign s = s0;
    s.body_coils = n;
    analyse(s, {{"mode", "coils_for_rate"}, {"target_nmm_per_rad", o.target.value}},
            "coils for " + fmt("%.4g N·mm/rad", o.target.value) + ": " + fmt("%.4f", n) + "\n");
    return;
  }
  if (geom == 2 && !o.wire.given()) {
    if (!(o.od.value > 0)) throw InputError("command line", 0, "--od-mm", "must be > 0");
    if (!(o.coils.value > 0)) throw InputError("command line", 0, "--coils", "must be > 0");
    const double d = sp::torsion_wire_for_rate(o.od.value * 1e-3, o.coils.value, target, mat, rm,
                                               leg1, leg2, "--target-nmm-per-rad");
    sp::TorsionSpringDesign s{d, o.od.value * 1e-3, o.coils.value, leg1, leg2, mat};
    analyse(s, {{"mode", "wire_for_rate"}, {"target_nmm_per_rad", o.target.value}},
            "wire for " + fmt("%.4g N·mm/rad", o.target.value) + ": " + fmt("%.4f mm", d * 1e3) +
                " (continuous; the tuner rounds to standard wire)\n");
    return;
  }
  if (geom != 0)
    throw InputError("command line", 0, "--target-nmm-per-rad",
                     "give it with --wire-mm and --od-mm (solve coils), with --od-mm and --coils "
                     "(solve wire), or with none of them (tune within --max-od-mm/--max-coils)");
  require_given(o.max_od, "--max-od-mm", "for the tuner");
  require_given(o.max_coils, "--max-coils", "for the tuner");
  const sp::TorsionSpace space = torsion_space(o, leg1, leg2, theta, arbor, mat, rm);
  const auto r = sp::propose_torsion_springs(target, space, o.common.top);
  if (r.proposals.empty())
    throw InputError("command line", 0, "--max-od-mm",
                     "no standard spring fits: " + std::to_string(r.considered) +
                         " considered within --max-od-mm/--max-coils, none within the allowable "
                         "stress at --deflection-deg (and --arbor-mm / --max-body-length-mm)");
  nlohmann::json j = sp::to_json(target, space, r);
  j["mode"] = "tune";
  const std::string t = torsion_proposals_text(o, space, r);
  print(o.common, j, t);
}

// --- extension -------------------------------------------------------------------------------

struct ExtensionOpts {
  Common common;
  Opt wire, od, coils, target, max_od, max_coils, max_free_length;
  double extension_mm = 0, initial_tension_n = 0, hook_r2_mm = 0;
};

std::string extension_text(const sp::ExtensionSpringDesign& s, const sp::ExtensionAnalysis& a) {
  std::string t;
  t += "extension spring " + fmt("%.3g", s.wire_diameter_m * 1e3) + " x " +
       fmt("%.4g", s.outer_diameter_m * 1e3) + " mm x " + fmt("%.4g", s.body_coils) +
       " body coils, " + foldhand::model::wire_material_name(s.material) + "\n";
  t += "  index C " + fmt("%.3f", a.spring_index) + ", active coils Na " +
       fmt("%.4g", a.active_coils) + " (N_b + G/E), free length " +
       fmt("%.4g mm", a.free_length_m * 1e3) + " inside hooks\n";
  t += "  rate                 " + fmt("%.4g N/mm", a.rate_n_per_m * 1e-3) + "\n";
  t += "  extension            " + fmt("%.4g mm", a.extension_m * 1e3) + " -> force " +
       fmt("%.4g N", a.force_n) + " (initial tension " + fmt("%.4g N", s.initial_tension_n) + ")\n";
  t += "  body shear (K_W " + fmt("%.4f", a.wahl_kw) + ")  " +
       fmt("%.4g MPa", a.body_stress_pa * 1e-6) + " / allowable " +
       fmt("%.4g MPa", a.body_allowable_pa * 1e-6) + "\n";
  t += "  hook bending at A    " + fmt("%.4g MPa", a.hook_bending_stress_pa * 1e-6) +
       " / allowable " + fmt("%.4g MPa", a.hook_bending_allowable_pa * 1e-6) + "\n";
  t += "  hook torsion at B    " + fmt("%.4g MPa", a.hook_torsion_stress_pa * 1e-6) +
       " / allowable " + fmt("%.4g MPa", a.hook_torsion_allowable_pa * 1e-6) + " (r2 " +
       fmt("%.3g mm", s.bend_radius_m() * 1e3) + ")\n";
  t += "  S_ut " + fmt("%.4g MPa", a.tensile_strength_pa * 1e-6) + "; stress margin " +
       fmt("%.1f %%", a.stress_margin * 100) + " (" + a.governing + " governs)" +
       (a.within_allowable() ? "" : "  ** OVER THE ALLOWABLE **") + "; max extension " +
       fmt("%.4g mm", a.max_extension_m * 1e3) + "\n";
  t += "  preferred initial tension " + fmt("%.3g", a.preferred_initial_tension_min_n) + "–" +
       fmt("%.3g N", a.preferred_initial_tension_max_n) + " (Shigley Eq. 10-40)\n";
  return t;
}

void run_extension(ExtensionOpts& o) {
  const auto mat = sp::parse_wire_material(o.common.material, "--material");
  for (auto [opt, name] : {std::pair{&o.wire, "--wire-mm"},
                           {&o.od, "--od-mm"},
                           {&o.coils, "--coils"},
                           {&o.target, "--target-n-per-mm"},
                           {&o.max_od, "--max-od-mm"},
                           {&o.max_coils, "--max-coils"},
                           {&o.max_free_length, "--max-free-length-mm"}})
    require_finite(*opt, name);
  if (!std::isfinite(o.extension_mm) || o.extension_mm < 0)
    throw InputError("command line", 0, "--extension-mm", "must be ≥ 0");
  if (!std::isfinite(o.initial_tension_n) || o.initial_tension_n < 0)
    throw InputError("command line", 0, "--initial-tension-n", "must be ≥ 0");
  if (!std::isfinite(o.hook_r2_mm) || o.hook_r2_mm < 0)
    throw InputError("command line", 0, "--hook-r2-mm", "must be ≥ 0");
  const sp::ExtensionKeys keys{"--wire-mm", "--od-mm", "--coils", "--initial-tension-n",
                               "--hook-r2-mm"};
  const double y = o.extension_mm * 1e-3;
  auto make = [&](double d, double od, double n) {
    sp::ExtensionSpringDesign s;
    s.wire_diameter_m = d;
    s.outer_diameter_m = od;
    s.body_coils = n;
    s.initial_tension_n = o.initial_tension_n;
    s.hook_bend_radius_m = o.hook_r2_mm * 1e-3;
    s.material = mat;
    return s;
  };
  require_min_index(o.common.min_index);
  auto analyse = [&](const sp::ExtensionSpringDesign& s, nlohmann::json extra, std::string head) {
    sp::validate(s, keys, o.common.min_index);
    const auto a = sp::analyse_extension(s, y);
    nlohmann::json j = sp::to_json(s, a);
    for (auto& [k, v] : extra.items()) j[k] = v;
    print(o.common, j, head + extension_text(s, a));
  };

  if (!o.target.given()) {
    require_given(o.wire, "--wire-mm", "to analyse a spring (or give --target-n-per-mm)");
    require_given(o.od, "--od-mm", "to analyse a spring");
    require_given(o.coils, "--coils", "to analyse a spring");
    analyse(make(o.wire.value * 1e-3, o.od.value * 1e-3, o.coils.value), {{"mode", "analyse"}}, "");
    return;
  }
  const double target = o.target.value * 1e3;  // N/mm -> N/m
  if (!(target > 0)) throw InputError("command line", 0, "--target-n-per-mm", "must be > 0");
  const int geom = o.wire.given() + o.od.given() + o.coils.given();
  if (geom == 2 && !o.coils.given()) {
    auto s = make(o.wire.value * 1e-3, o.od.value * 1e-3, 1.0);
    sp::validate(s, keys, o.common.min_index);
    s.body_coils = sp::extension_coils_for_rate(s.wire_diameter_m, s.outer_diameter_m, target, mat,
                                                "--target-n-per-mm");
    analyse(s, {{"mode", "coils_for_rate"}, {"target_n_per_mm", o.target.value}},
            "body coils for " + fmt("%.4g N/mm", o.target.value) + ": " +
                fmt("%.4f", s.body_coils) + "\n");
    return;
  }
  if (geom != 0)
    throw InputError("command line", 0, "--target-n-per-mm",
                     "give it with --wire-mm and --od-mm (solve coils) or with none of them "
                     "(tune within --max-od-mm/--max-coils)");
  require_given(o.max_od, "--max-od-mm", "for the tuner");
  require_given(o.max_coils, "--max-coils", "for the tuner");
  sp::ExtensionSpace space;
  set_envelope(o, space);
  space.working_extension_m = y;
  space.initial_tension_n = o.initial_tension_n;
  if (o.max_free_length.given()) {
    if (!(o.max_free_length.value > 0))
      throw InputError("command line", 0, "--max-free-length-mm", "must be > 0");
    space.max_free_length_m = o.max_free_length.value * 1e-3;
  }
  space.material = mat;
  space.grid = grid_from(o.common);
  if (space.grid.min_coils > space.max_coils)
    throw InputError("command line", 0, "--min-coils", "must be ≤ --max-coils");
  const auto r = sp::propose_extension_springs(target, space, o.common.top);
  if (r.proposals.empty())
    throw InputError("command line", 0, "--max-od-mm",
                     "no standard spring fits: " + std::to_string(r.considered) +
                         " considered within --max-od-mm/--max-coils, none within the allowable "
                         "stresses at --extension-mm (and --max-free-length-mm)");
  nlohmann::json j = sp::to_json(target, space, r);
  j["mode"] = "tune";
  std::string t = "target " + fmt("%.4g N/mm", o.target.value) + ", " + std::to_string(r.feasible) +
                  " of " + std::to_string(r.considered) + " candidates feasible\n";
  t += "  #  wire_mm   od_mm  coils  rate_N/mm    err_%   force_N  margin_%  governs\n";
  int i = 1;
  for (const auto& p : r.proposals) {
    char line[180];
    std::snprintf(line, sizeof line, "%3d  %6.2f  %6.2f  %5.2f  %10.4g  %+6.2f  %8.4g  %8.1f  %s\n",
                  i++, p.design.wire_diameter_m * 1e3, p.design.outer_diameter_m * 1e3,
                  p.design.body_coils, p.rate_n_per_m * 1e-3, p.rate_error * 100,
                  p.analysis.force_n, p.analysis.stress_margin * 100, p.analysis.governing);
    t += line;
  }
  print(o.common, j, t);
}

Opt& bind(CLI::App* c, Opt& o, const char* name, const char* help) {
  o.opt = c->add_option(name, o.value, help);
  return o;
}

foldhand::cli::Command reg("springs", 400, [](CLI::App& app) {
  auto* springs = app.add_subcommand(
      "springs", "Spring tuner: torsion/extension spring rate, stress and real-spring proposals");
  springs->require_subcommand(1);

  auto to = std::make_shared<TorsionOpts>();
  auto* t = springs->add_subcommand(
      "torsion",
      "Helical torsion spring: analyse (--wire-mm --od-mm --coils), solve coils or wire for "
      "--target-nmm-per-rad, or propose standard springs (--target-nmm-per-rad --max-od-mm "
      "--max-coils)");
  bind(t, to->wire, "--wire-mm", "Wire diameter d (mm)");
  bind(t, to->od, "--od-mm", "Outer coil diameter OD (mm); D = OD − d");
  bind(t, to->coils, "--coils", "Body coils N_b (the paper's total coils)");
  bind(t, to->target, "--target-nmm-per-rad", "Target rate (N·mm/rad)");
  bind(t, to->max_od, "--max-od-mm", "Tuner: largest outer diameter (mm)");
  bind(t, to->max_coils, "--max-coils", "Tuner: most coils");
  bind(t, to->arbor, "--arbor-mm", "Arbor (pin) diameter the wound coil must clear (mm)");
  bind(t, to->max_body_length, "--max-body-length-mm", "Tuner: longest wound body (mm)");
  t->add_option("--leg1-mm", to->leg1_mm, "Straight leg 1 length (mm), Shigley end coils")
      ->capture_default_str();
  t->add_option("--leg2-mm", to->leg2_mm, "Straight leg 2 length (mm)")->capture_default_str();
  t->add_option("--deflection-deg", to->deflection_deg,
                "Working wind-up from the assembled position (deg)")
      ->capture_default_str();
  t->add_option("--preload-deg", to->preload_deg,
                "Wind-up already present when assembled (deg); adds to --deflection-deg")
      ->capture_default_str();
  t->add_option("--rate-model", to->rate_model,
                "Rate used for moments and the tuner: ideal (E·d⁴/64DN, the hand model's) | "
                "shigley (d⁴E/10.8DNa per turn)")
      ->capture_default_str();
  add_common(t, to->common);
  t->callback([to] { run_torsion(*to); });

  auto eo = std::make_shared<ExtensionOpts>();
  auto* e = springs->add_subcommand(
      "extension",
      "Helical extension spring (machine hooks): analyse (--wire-mm --od-mm --coils), solve coils "
      "for --target-n-per-mm, or propose standard springs (--target-n-per-mm --max-od-mm "
      "--max-coils)");
  bind(e, eo->wire, "--wire-mm", "Wire diameter d (mm)");
  bind(e, eo->od, "--od-mm", "Outer coil diameter OD (mm)");
  bind(e, eo->coils, "--coils", "Body coils N_b (active Na = N_b + G/E)");
  bind(e, eo->target, "--target-n-per-mm", "Target rate (N/mm)");
  bind(e, eo->max_od, "--max-od-mm", "Tuner: largest outer diameter (mm)");
  bind(e, eo->max_coils, "--max-coils", "Tuner: most body coils");
  bind(e, eo->max_free_length, "--max-free-length-mm",
       "Tuner: longest free length inside the hooks (mm)");
  e->add_option("--extension-mm", eo->extension_mm, "Working extension beyond free length (mm)")
      ->capture_default_str();
  e->add_option("--initial-tension-n", eo->initial_tension_n, "Initial tension F_i (N)")
      ->capture_default_str();
  e->add_option("--hook-r2-mm", eo->hook_r2_mm, "Hook bend radius r2 (mm); 0: 2.5·d")
      ->capture_default_str();
  add_common(e, eo->common);
  e->callback([eo] { run_extension(*eo); });
});

}  // namespace
