#include "optimize/springs/torsion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>

#include "model/hand/spring_rate.hpp"
#include "model/io/input_error.hpp"
#include "optimize/springs/input_checks.hpp"

namespace foldhand::optimize::springs {

namespace {
constexpr double kPi = std::numbers::pi;

using detail::fmt;
using detail::require;
}  // namespace

const char* rate_model_name(RateModel m) {
  return m == RateModel::kIdeal ? "ideal" : "shigley";
}

RateModel parse_rate_model(const std::string& text, const std::string& key) {
  if (text == "ideal") return RateModel::kIdeal;
  if (text == "shigley") return RateModel::kShigley;
  throw InputError("command line", 0, key,
                   "unknown rate model '" + text + "' (expected ideal or shigley)");
}

void require_spring_index(double d, double od, double min_index, const char* key) {
  const double c = (od - d) / d;
  const bool physical = c > 1.0;
  if (physical && !(min_index > 1.0 && c < min_index)) return;
  std::string msg = "spring index C = D/d = (OD − d)/d = " + fmt(c) + " (OD " + fmt(od * 1e3) +
                    " mm, wire " + fmt(d * 1e3) + " mm) ";
  if (!physical)
    msg += "is not above 1: the coil would have no bore and Wahl's factor is singular or negative";
  else
    msg += "is below " + fmt(min_index) +
           ", the smallest index a spring maker winds reliably (Shigley §10-2, SMI: C ≥ 4)";
  msg += "; use a larger outer diameter or a thinner wire (OD ≥ " +
         fmt((std::max(min_index, 1.0) + 1.0) * d * 1e3) + " mm for this wire)";
  require(false, key, msg);
}

void validate(const TorsionSpringDesign& s, const TorsionKeys& k, double min_index) {
  const double d = s.wire_diameter_m, od = s.outer_diameter_m;
  detail::require_coil_body(d, od, s.body_coils, min_index, k.wire, k.od, k.coils);
  require(std::isfinite(s.leg1_m) && s.leg1_m >= 0, k.leg1,
          "leg length must be ≥ 0 (got " + fmt(s.leg1_m * 1e3) + " mm)");
  require(std::isfinite(s.leg2_m) && s.leg2_m >= 0, k.leg2,
          "leg length must be ≥ 0 (got " + fmt(s.leg2_m * 1e3) + " mm)");
}

model::TorsionSpringGeometry to_geometry(const TorsionSpringDesign& s, double free_leg_angle_rad) {
  model::TorsionSpringGeometry g;
  g.wire_diameter_m = s.wire_diameter_m;
  g.outer_diameter_m = s.outer_diameter_m;
  g.total_coils = s.body_coils;
  g.free_leg_angle_rad = free_leg_angle_rad;
  g.material = s.material;
  return g;
}

TorsionSpringDesign from_geometry(const model::TorsionSpringGeometry& g) {
  TorsionSpringDesign s;
  s.wire_diameter_m = g.wire_diameter_m;
  s.outer_diameter_m = g.outer_diameter_m;
  s.body_coils = g.total_coils;
  s.material = g.material;
  return s;
}

TorsionRates torsion_rates(const TorsionSpringDesign& s) {
  TorsionRates r;
  // The ideal rate is the hand model's formula, not a copy of it.
  r.ideal_nm_per_rad = model::torsion_rate_nm_per_rad(to_geometry(s));
  const double e = model::wire_properties(s.material).youngs_modulus_pa;
  const double d = s.wire_diameter_m, dm = s.mean_diameter_m();
  r.end_coils = (s.leg1_m + s.leg2_m) / (3.0 * kPi * dm);
  r.active_coils = s.body_coils + r.end_coils;
  r.shigley_nm_per_turn = d * d * d * d * e / (10.8 * dm * r.active_coils);
  r.shigley_nm_per_rad = r.shigley_nm_per_turn / (2.0 * kPi);
  return r;
}

double torsion_rate_nm_per_rad(const TorsionSpringDesign& s, RateModel m) {
  return torsion_rates(s).of(m);
}

double torsion_coils_for_rate(double d, double od, double target, model::WireMaterial mat,
                              RateModel m, double leg1, double leg2, const char* key) {
  require(std::isfinite(target) && target > 0, key, "target rate must be > 0");
  TorsionSpringDesign s{d, od, 1.0, leg1, leg2, mat};
  validate(s);
  const TorsionRates one = torsion_rates(s);  // rate ∝ 1/N (ideal) or 1/N_a (Shigley)
  double n = 0;
  if (m == RateModel::kIdeal) {
    n = one.ideal_nm_per_rad / target;
  } else {
    n = one.shigley_nm_per_rad * one.active_coils / target - one.end_coils;
  }
  require(n > 0, key,
          "no positive coil count gives " + fmt(target * 1e3) +
              " N·mm/rad with this wire, OD and legs (the legs alone are softer)");
  return n;
}

double torsion_wire_for_rate(double od, double coils, double target, model::WireMaterial mat,
                             RateModel m, double leg1, double leg2, const char* key) {
  require(std::isfinite(target) && target > 0, key, "target rate must be > 0");
  require(std::isfinite(od) && od > 0, "od_mm", "outer diameter must be > 0");
  require(std::isfinite(coils) && coils > 0, "coils", "coil count must be > 0");
  auto rate = [&](double d) { return torsion_rate_nm_per_rad({d, od, coils, leg1, leg2, mat}, m); };
  // d⁴/(OD − d) (times a factor falling slowly with D for Shigley's legs) rises from 0 to ∞ on
  // (0, OD): bisection brackets the root.
  double lo = od * 1e-6, hi = od * (1 - 1e-9);
  require(rate(lo) < target, key, "target rate is below any wire for this OD and coil count");
  for (int i = 0; i < 200 && hi - lo > 1e-13; ++i) {
    const double mid = 0.5 * (lo + hi);
    (rate(mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TorsionAnalysis analyse_torsion(const TorsionSpringDesign& s, double deflection_rad, RateModel m,
                                std::optional<double> arbor) {
  validate(s);
  const SpringMaterial& mat = spring_material(s.material);
  TorsionAnalysis a;
  a.rates = torsion_rates(s);
  a.rate_model = m;
  a.spring_index = s.spring_index();
  a.wahl_ki = wahl_inner_factor(a.spring_index);
  a.deflection_rad = std::abs(deflection_rad);
  const double k = a.rates.of(m);
  a.moment_nm = k * a.deflection_rad;
  a.stress_pa = torsion_bending_stress_pa(a.moment_nm, s.wire_diameter_m, a.spring_index);
  a.tensile_strength_pa = minimum_tensile_strength_pa(mat, s.wire_diameter_m);
  a.allowable_fraction = mat.torsion_yield_fraction;
  a.allowable_pa = a.allowable_fraction * a.tensile_strength_pa;
  a.safety_factor =
      a.stress_pa > 0 ? a.allowable_pa / a.stress_pa : std::numeric_limits<double>::infinity();
  a.stress_margin = 1.0 - a.stress_pa / a.allowable_pa;
  // σ is linear in θ: θ_max = allowable / (σ per radian).
  const double stress_per_rad = torsion_bending_stress_pa(k, s.wire_diameter_m, a.spring_index);
  a.max_deflection_rad = a.allowable_pa / stress_per_rad;
  // Only the body's share of the wind-up closes the coils (Shigley Eq. 10-54 uses θ'_c, the body
  // deflection); without legs in the rate model that share is all of it.
  const double body_share = m == RateModel::kShigley ? s.body_coils / a.rates.active_coils : 1.0;
  const double body_turns = a.deflection_rad * body_share / (2.0 * kPi);
  a.wound_mean_diameter_m = s.mean_diameter_m() * s.body_coils / (s.body_coils + body_turns);
  a.wound_inner_diameter_m = a.wound_mean_diameter_m - s.wire_diameter_m;
  a.wound_body_length_m = s.wire_diameter_m * (s.body_coils + 1.0 + body_turns);
  a.arbor_diameter_m = arbor;
  if (arbor) {
    a.arbor_clearance_m = a.wound_inner_diameter_m - *arbor;
    a.fits_arbor = *a.arbor_clearance_m > 0;
  }
  return a;
}

}  // namespace foldhand::optimize::springs
