#include "optimize/springs/extension.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "model/hand/spring_rate.hpp"
#include "model/io/input_error.hpp"
#include "optimize/springs/input_checks.hpp"
#include "optimize/springs/torsion.hpp"

namespace foldhand::optimize::springs {

namespace {
constexpr double kPi = std::numbers::pi;

using detail::fmt;
using detail::require;

double g_over_e(model::WireMaterial m) {
  const auto p = model::wire_properties(m);
  return p.shear_modulus_pa / p.youngs_modulus_pa;
}
}  // namespace

void validate(const ExtensionSpringDesign& s, const ExtensionKeys& k, double min_index) {
  const double d = s.wire_diameter_m, od = s.outer_diameter_m;
  detail::require_coil_body(d, od, s.body_coils, min_index, k.wire, k.od, k.coils);
  require(std::isfinite(s.initial_tension_n) && s.initial_tension_n >= 0, k.initial_tension,
          "initial tension must be ≥ 0 N");
  require(std::isfinite(s.hook_bend_radius_m) && s.hook_bend_radius_m >= 0 &&
              (s.hook_bend_radius_m == 0 || 2.0 * s.hook_bend_radius_m / d > 1.0),
          k.hook_r2, "hook bend radius r2 must be 0 (default 2.5·d) or exceed d/2");
}

double extension_active_coils(const ExtensionSpringDesign& s) {
  return s.body_coils + g_over_e(s.material);
}

double extension_rate_n_per_m(const ExtensionSpringDesign& s) {
  // The hand model's formula with the hook allowance in Nₐ.
  return model::extension_rate_n_per_m(s.wire_diameter_m, s.outer_diameter_m,
                                       extension_active_coils(s), s.material);
}

double extension_coils_for_rate(double d, double od, double target, model::WireMaterial mat,
                                const char* key) {
  require(std::isfinite(target) && target > 0, key, "target rate must be > 0");
  ExtensionSpringDesign s;
  s.wire_diameter_m = d;
  s.outer_diameter_m = od;
  s.body_coils = 1.0;
  s.material = mat;
  validate(s);
  // k ∝ 1/Nₐ: Nₐ = k(Nₐ = 1)/target.
  const double k1 = model::extension_rate_n_per_m(d, od, 1.0, mat);
  const double nb = k1 / target - g_over_e(mat);
  require(nb > 0, key,
          "no positive body-coil count reaches " + fmt(target * 1e-3) +
              " N/mm with this wire and OD (the hooks alone are softer)");
  return nb;
}

ExtensionAnalysis analyse_extension(const ExtensionSpringDesign& s, double extension_m) {
  validate(s);
  const SpringMaterial& mat = spring_material(s.material);
  ExtensionAnalysis a;
  const double d = s.wire_diameter_m, dm = s.mean_diameter_m();
  const double c = s.spring_index();
  a.active_coils = extension_active_coils(s);
  a.rate_n_per_m = extension_rate_n_per_m(s);
  a.spring_index = c;
  a.wahl_kw = wahl_factor(c);
  a.free_length_m = (2.0 * c - 1.0 + s.body_coils) * d;
  a.extension_m = std::max(0.0, extension_m);
  a.force_n = s.initial_tension_n + a.rate_n_per_m * a.extension_m;
  a.tensile_strength_pa = minimum_tensile_strength_pa(mat, d);

  const double shear_per_n = 8.0 * dm / (kPi * d * d * d);  // uncorrected τ per newton
  a.body_stress_pa = a.wahl_kw * shear_per_n * a.force_n;
  a.body_allowable_pa = mat.extension_body_fraction * a.tensile_strength_pa;

  a.hook_bending_factor = wahl_inner_factor(c);  // C₁ = 2r₁/d = C for a full loop
  const double bend_per_n =
      a.hook_bending_factor * 16.0 * dm / (kPi * d * d * d) + 4.0 / (kPi * d * d);
  a.hook_bending_stress_pa = bend_per_n * a.force_n;
  a.hook_bending_allowable_pa = mat.extension_hook_bending_fraction * a.tensile_strength_pa;

  const double c2 = 2.0 * s.bend_radius_m() / d;
  a.hook_torsion_factor = (4.0 * c2 - 1.0) / (4.0 * c2 - 4.0);
  a.hook_torsion_stress_pa = a.hook_torsion_factor * shear_per_n * a.force_n;
  a.hook_torsion_allowable_pa = mat.extension_hook_torsion_fraction * a.tensile_strength_pa;

  a.initial_stress_pa = shear_per_n * s.initial_tension_n;
  const double tau_mid = 231.0 / std::exp(0.105 * c) * 1e6;
  const double tau_half = 6.9 * (4.0 - (c - 3.0) / 6.5) * 1e6;
  a.preferred_initial_tension_min_n = std::max(0.0, (tau_mid - tau_half) / shear_per_n);
  a.preferred_initial_tension_max_n = std::max(0.0, (tau_mid + tau_half) / shear_per_n);

  // Every stress is proportional to F: the governing point has the least allowable per unit stress.
  struct Point {
    const char* name;
    double per_n, allowable;
  };
  const Point pts[] = {
      {"body", a.wahl_kw * shear_per_n, a.body_allowable_pa},
      {"hook_bending", bend_per_n, a.hook_bending_allowable_pa},
      {"hook_torsion", a.hook_torsion_factor * shear_per_n, a.hook_torsion_allowable_pa}};
  const Point* gov = &pts[0];
  for (const auto& p : pts)
    if (p.allowable / p.per_n < gov->allowable / gov->per_n) gov = &p;
  a.governing = gov->name;
  const double f_max = gov->allowable / gov->per_n;
  a.stress_margin = 1.0 - a.force_n / f_max;
  a.max_extension_m = std::max(0.0, (f_max - s.initial_tension_n) / a.rate_n_per_m);
  return a;
}

}  // namespace foldhand::optimize::springs
