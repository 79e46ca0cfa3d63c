#pragma once
// Helical torsion springs: rate from wire geometry and back, bending stress with Wahl's inner-fibre
// factor against the material's allowable, and the coil diameter under wind-up.
//
// Rates (README.md):
//  - ideal: k = E·d⁴ / (64·D·N), the hand model's own formula (model/hand/spring_rate.hpp), with
//    D = OD − d and N the body coils (straight legs contribute nothing);
//  - Shigley (Eq. 10-51): k' = d⁴·E / (10.8·D·Nₐ) per turn, Nₐ = N_b + (l₁ + l₂)/(3πD); the 10.8
//    (instead of 64/2π = 10.19) is Shigley's allowance for coil-to-coil friction; k = k'/(2π) per
//    rad.
// Stress: σ = K_i·32·M / (π·d³), K_i = (4C² − C − 1) / (4C(C − 1)), C = D/d (Shigley Eq. 10-43/44).
#include <optional>
#include <string>

#include "model/hand/hand.hpp"
#include "optimize/springs/material.hpp"

namespace foldhand::optimize::springs {

// Which rate formula a computation uses. The hand model uses the ideal one, so a spring written
// back into a hand file reproduces its rate only under kIdeal (the default everywhere here).
enum class RateModel { kIdeal, kShigley };

const char* rate_model_name(RateModel m);
RateModel parse_rate_model(const std::string& text, const std::string& key);

struct TorsionSpringDesign {
  double wire_diameter_m = 0;
  double outer_diameter_m = 0;
  double body_coils = 0;  // N_b (the paper's "total coils")
  double leg1_m = 0;      // straight leg lengths, used by the Shigley form only
  double leg2_m = 0;
  model::WireMaterial material = model::WireMaterial::kMusicWire;

  double mean_diameter_m() const { return outer_diameter_m - wire_diameter_m; }
  double spring_index() const { return mean_diameter_m() / wire_diameter_m; }
};

// The option names that validation errors cite (the CLI passes its own).
struct TorsionKeys {
  const char* wire = "wire_mm";
  const char* od = "od_mm";
  const char* coils = "coils";
  const char* leg1 = "leg1_mm";
  const char* leg2 = "leg2_mm";
};

// The smallest spring index C = D/d the CLI accepts by default (`--min-index`), also the tuner's
// default floor: below C ≈ 4 the wire is bent past what a coiler forms reliably and the inner
// fibre is overstressed in winding (Shigley, Mechanical Engineering Design, 9th ed., §10-2:
// "the preferred range of C is 4 to 12"; SMI Handbook of Spring Design: indexes below 4 are
// difficult to manufacture). Below C = 1 the coil has no bore at all and Wahl's factor
// K_i = (4C² − C − 1)/(4C(C − 1)) is singular (C = 1) or negative, so C > 1 is always required.
inline constexpr double kMinSpringIndex = 4.0;

// Throws InputError (naming the key) unless d > 0, OD > d, C = D/d > 1 and C ≥ `min_index`,
// coils > 0, legs ≥ 0, all finite. The default min_index (1) is the physical floor; the CLI
// passes kMinSpringIndex (or the user's --min-index). The index is reported against `keys.od`.
void validate(const TorsionSpringDesign& s, const TorsionKeys& keys = {}, double min_index = 1.0);

// The index check alone (used by both spring kinds): d, OD in metres.
void require_spring_index(double wire_diameter_m, double outer_diameter_m, double min_index,
                          const char* key);

// The hand model's value type for this spring (body coils as the model's total coils).
model::TorsionSpringGeometry to_geometry(const TorsionSpringDesign& s,
                                         double free_leg_angle_rad = 0);
TorsionSpringDesign from_geometry(const model::TorsionSpringGeometry& g);

template <typename T>
T wahl_inner_factor(const T& c) {
  return (4.0 * c * c - c - 1.0) / (4.0 * c * (c - 1.0));
}

// σ = K_i·32·M/(π d³) in Pa for a moment M (N·m) on wire d (m) at spring index C.
template <typename T>
T torsion_bending_stress_pa(const T& moment_nm, const T& wire_diameter_m, const T& c) {
  return wahl_inner_factor(c) * 32.0 * moment_nm /
         (3.14159265358979323846 * wire_diameter_m * wire_diameter_m * wire_diameter_m);
}

struct TorsionRates {
  double ideal_nm_per_rad;
  double shigley_nm_per_turn;
  double shigley_nm_per_rad;
  double end_coils;     // N_e = (l1 + l2) / (3πD)
  double active_coils;  // N_a = N_b + N_e
  double of(RateModel m) const {
    return m == RateModel::kIdeal ? ideal_nm_per_rad : shigley_nm_per_rad;
  }
};

TorsionRates torsion_rates(const TorsionSpringDesign& s);
double torsion_rate_nm_per_rad(const TorsionSpringDesign& s, RateModel m = RateModel::kIdeal);

// Body coils N_b that give `target_nm_per_rad` with this wire, OD and legs (continuous, may be
// ≤ 0 when the legs alone are softer than the target: then InputError naming `key`).
double torsion_coils_for_rate(double wire_diameter_m, double outer_diameter_m,
                              double target_nm_per_rad, model::WireMaterial mat,
                              RateModel m = RateModel::kIdeal, double leg1_m = 0, double leg2_m = 0,
                              const char* key = "target_nmm_per_rad");

// Wire diameter d (continuous, 0 < d < OD) that gives the target with this OD and coil count. The
// rate grows monotonically with d at fixed OD (d⁴/(OD − d)), so bisection is exact to 1e-12 m.
double torsion_wire_for_rate(double outer_diameter_m, double body_coils, double target_nm_per_rad,
                             model::WireMaterial mat, RateModel m = RateModel::kIdeal,
                             double leg1_m = 0, double leg2_m = 0,
                             const char* key = "target_nmm_per_rad");

struct TorsionAnalysis {
  TorsionRates rates;
  RateModel rate_model;        // the rate used for the moment
  double spring_index;         // C = D/d
  double wahl_ki;              // K_i
  double deflection_rad;       // wind-up from the free position (≥ 0, closing the coils)
  double moment_nm;            // k·θ
  double stress_pa;            // σ at the inner fibre
  double tensile_strength_pa;  // S_ut = A/d^m
  double allowable_pa;         // fraction · S_ut
  double allowable_fraction;
  double safety_factor;           // allowable / σ (infinite at zero deflection)
  double stress_margin;           // 1 − σ/allowable: ≥ 0 is within the allowable
  double max_deflection_rad;      // wind-up at which σ reaches the allowable
  double wound_mean_diameter_m;   // D' = D·N_b / (N_b + θ_body/2π)
  double wound_inner_diameter_m;  // D' − d
  double wound_body_length_m;     // d·(N_b + 1 + θ_body/2π): the body grows one wire per turn
  std::optional<double> arbor_diameter_m;
  std::optional<double> arbor_clearance_m;  // wound inner diameter − arbor
  bool fits_arbor = true;                   // clearance > 0 (true without an arbor)
  bool within_allowable() const { return stress_margin >= 0; }
};

// Analyses the spring wound `deflection_rad` from free (negative values are taken by magnitude:
// torsion springs are loaded in the winding sense; Shigley §10-12).
TorsionAnalysis analyse_torsion(const TorsionSpringDesign& s, double deflection_rad,
                                RateModel m = RateModel::kIdeal,
                                std::optional<double> arbor_diameter_m = std::nullopt);

}  // namespace foldhand::optimize::springs
