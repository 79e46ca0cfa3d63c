#include "optimize/springs/spring_json.hpp"

#include <cmath>
#include <numbers>

#include "model/hand/spring_rate.hpp"
#include "model/util/angle.hpp"
#include "optimize/springs/wire_table.hpp"

namespace foldhand::optimize::springs {

namespace {
// JSON has no infinity: a spring at zero deflection has no finite safety factor.
nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nullptr;
}

nlohmann::json grid_json(const GridOptions& g) {
  nlohmann::json j;
  j["od_step_mm"] = g.od_step_m * 1e3;
  j["coil_step"] = g.coil_step;
  j["min_coils"] = g.min_coils;
  j["min_index"] = g.min_index;
  j["max_index"] = g.max_index;
  j["rate_tolerance_pct"] = g.rate_tolerance * 100;
  nlohmann::json w = nlohmann::json::array();
  if (g.wires_m.empty()) {
    for (double d : standard_wire_diameters_m()) w.push_back(d * 1e3);
  } else {
    for (double d : g.wires_m) w.push_back(d * 1e3);
  }
  j["wires_mm"] = w;
  return j;
}
}  // namespace

nlohmann::json to_json(const TorsionSpringDesign& s) {
  nlohmann::json j;
  j["wire_mm"] = s.wire_diameter_m * 1e3;
  j["od_mm"] = s.outer_diameter_m * 1e3;
  j["mean_diameter_mm"] = s.mean_diameter_m() * 1e3;
  j["coils"] = s.body_coils;
  j["leg1_mm"] = s.leg1_m * 1e3;
  j["leg2_mm"] = s.leg2_m * 1e3;
  j["material"] = model::wire_material_name(s.material);
  return j;
}

nlohmann::json to_json(const TorsionSpringDesign& s, const TorsionAnalysis& a) {
  nlohmann::json j;
  j["spring"] = to_json(s);
  j["rate_model"] = rate_model_name(a.rate_model);
  j["rate_nmm_per_rad"] = a.rates.of(a.rate_model) * 1e3;
  j["rate_ideal_nmm_per_rad"] = a.rates.ideal_nm_per_rad * 1e3;
  j["rate_shigley_nmm_per_rad"] = a.rates.shigley_nm_per_rad * 1e3;
  j["rate_shigley_nmm_per_turn"] = a.rates.shigley_nm_per_turn * 1e3;
  j["end_coils"] = a.rates.end_coils;
  j["active_coils"] = a.rates.active_coils;
  j["spring_index"] = a.spring_index;
  j["wahl_ki"] = a.wahl_ki;
  j["deflection_deg"] = a.deflection_rad * kRadToDeg;
  j["moment_nmm"] = a.moment_nm * 1e3;
  j["stress_mpa"] = a.stress_pa * 1e-6;
  j["tensile_strength_mpa"] = a.tensile_strength_pa * 1e-6;
  j["allowable_fraction"] = a.allowable_fraction;
  j["allowable_mpa"] = a.allowable_pa * 1e-6;
  j["safety_factor"] = finite_or_null(a.safety_factor);
  j["stress_margin"] = a.stress_margin;
  j["within_allowable"] = a.within_allowable();
  j["max_deflection_deg"] = a.max_deflection_rad * kRadToDeg;
  j["wound_mean_diameter_mm"] = a.wound_mean_diameter_m * 1e3;
  j["wound_inner_diameter_mm"] = a.wound_inner_diameter_m * 1e3;
  j["wound_body_length_mm"] = a.wound_body_length_m * 1e3;
  if (a.arbor_diameter_m) {
    j["arbor_mm"] = *a.arbor_diameter_m * 1e3;
    j["arbor_clearance_mm"] = *a.arbor_clearance_m * 1e3;
  }
  j["fits_arbor"] = a.fits_arbor;
  return j;
}

nlohmann::json to_json(const TorsionProposal& p) {
  nlohmann::json j = to_json(p.design, p.analysis);
  j["rate_error_pct"] = p.rate_error * 100;
  return j;
}

nlohmann::json to_json(double target, const TorsionSpace& sp, const TorsionSearch& r) {
  nlohmann::json j;
  j["target_nmm_per_rad"] = target * 1e3;
  nlohmann::json s;
  s["max_od_mm"] = sp.max_outer_diameter_m * 1e3;
  s["max_coils"] = sp.max_coils;
  s["leg1_mm"] = sp.leg1_m * 1e3;
  s["leg2_mm"] = sp.leg2_m * 1e3;
  s["deflection_deg"] = sp.working_deflection_rad * kRadToDeg;
  if (sp.arbor_diameter_m) s["arbor_mm"] = *sp.arbor_diameter_m * 1e3;
  if (sp.max_body_length_m) s["max_body_length_mm"] = *sp.max_body_length_m * 1e3;
  s["material"] = model::wire_material_name(sp.material);
  s["rate_model"] = rate_model_name(sp.rate_model);
  s["grid"] = grid_json(sp.grid);
  j["space"] = s;
  j["candidates_considered"] = r.considered;
  j["candidates_feasible"] = r.feasible;
  nlohmann::json ps = nlohmann::json::array();
  for (const auto& p : r.proposals) ps.push_back(to_json(p));
  j["proposals"] = ps;
  return j;
}

nlohmann::json to_json(const ExtensionSpringDesign& s) {
  nlohmann::json j;
  j["wire_mm"] = s.wire_diameter_m * 1e3;
  j["od_mm"] = s.outer_diameter_m * 1e3;
  j["mean_diameter_mm"] = s.mean_diameter_m() * 1e3;
  j["coils"] = s.body_coils;
  j["initial_tension_n"] = s.initial_tension_n;
  j["hook_r2_mm"] = s.bend_radius_m() * 1e3;
  j["material"] = model::wire_material_name(s.material);
  return j;
}

nlohmann::json to_json(const ExtensionSpringDesign& s, const ExtensionAnalysis& a) {
  nlohmann::json j;
  j["spring"] = to_json(s);
  j["rate_n_per_mm"] = a.rate_n_per_m * 1e-3;
  j["active_coils"] = a.active_coils;
  j["spring_index"] = a.spring_index;
  j["wahl_kw"] = a.wahl_kw;
  j["free_length_mm"] = a.free_length_m * 1e3;
  j["extension_mm"] = a.extension_m * 1e3;
  j["force_n"] = a.force_n;
  j["tensile_strength_mpa"] = a.tensile_strength_pa * 1e-6;
  j["body_stress_mpa"] = a.body_stress_pa * 1e-6;
  j["body_allowable_mpa"] = a.body_allowable_pa * 1e-6;
  j["hook_bending_factor"] = a.hook_bending_factor;
  j["hook_bending_stress_mpa"] = a.hook_bending_stress_pa * 1e-6;
  j["hook_bending_allowable_mpa"] = a.hook_bending_allowable_pa * 1e-6;
  j["hook_torsion_factor"] = a.hook_torsion_factor;
  j["hook_torsion_stress_mpa"] = a.hook_torsion_stress_pa * 1e-6;
  j["hook_torsion_allowable_mpa"] = a.hook_torsion_allowable_pa * 1e-6;
  j["initial_stress_mpa"] = a.initial_stress_pa * 1e-6;
  j["preferred_initial_tension_n"] = {a.preferred_initial_tension_min_n,
                                      a.preferred_initial_tension_max_n};
  j["stress_margin"] = a.stress_margin;
  j["governing"] = a.governing;
  j["within_allowable"] = a.within_allowable();
  j["max_extension_mm"] = a.max_extension_m * 1e3;
  return j;
}

nlohmann::json to_json(const ExtensionProposal& p) {
  nlohmann::json j = to_json(p.design, p.analysis);
  j["rate_error_pct"] = p.rate_error * 100;
  return j;
}

nlohmann::json to_json(double target, const ExtensionSpace& sp, const ExtensionSearch& r) {
  nlohmann::json j;
  j["target_n_per_mm"] = target * 1e-3;
  nlohmann::json s;
  s["max_od_mm"] = sp.max_outer_diameter_m * 1e3;
  s["max_coils"] = sp.max_coils;
  s["extension_mm"] = sp.working_extension_m * 1e3;
  s["initial_tension_n"] = sp.initial_tension_n;
  if (sp.max_free_length_m) s["max_free_length_mm"] = *sp.max_free_length_m * 1e3;
  s["material"] = model::wire_material_name(sp.material);
  s["grid"] = grid_json(sp.grid);
  j["space"] = s;
  j["candidates_considered"] = r.considered;
  j["candidates_feasible"] = r.feasible;
  nlohmann::json ps = nlohmann::json::array();
  for (const auto& p : r.proposals) ps.push_back(to_json(p));
  j["proposals"] = ps;
  return j;
}

}  // namespace foldhand::optimize::springs
