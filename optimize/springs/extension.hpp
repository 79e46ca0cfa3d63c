#pragma once
// Helical extension springs with machine (full-loop) hooks: rate, body shear with the Wahl factor,
// hook stresses and the preferred initial-tension range, after Shigley §10-11.
//
//  - rate k = G·d⁴ / (8·D³·Nₐ): the hand model's formula (model/hand/spring_rate.hpp); the hooks
//  add
//    G/E active turns, Nₐ = N_b + G/E (Shigley Eq. 10-39);
//  - body τ = K_W·8·F·D / (π·d³), K_W = (4C − 1)/(4C − 4) + 0.615/C (Wahl);
//  - hook bending at A (the loop, r₁ = D/2 so C₁ = C): σ_A = F·[(K)_A·16D/(πd³) + 4/(πd²)],
//    (K)_A = (4C₁² − C₁ − 1)/(4C₁(C₁ − 1)) (Eq. 10-34/35);
//  - hook torsion at B (the bend into the loop, radius r₂, C₂ = 2r₂/d): τ_B = (K)_B·8FD/(πd³),
//    (K)_B = (4C₂ − 1)/(4C₂ − 4) (Eq. 10-36); Shigley advises C₂ > 4;
//  - free length inside the hooks L₀ = (2C − 1 + N_b)·d (Eq. 10-37);
//  - preferred initial stress τ_i = 231/e^{0.105C} ± 6.9·(4 − (C − 3)/6.5) MPa (Eq. 10-40).
#include <string>

#include "model/hand/hand.hpp"
#include "optimize/springs/material.hpp"

namespace foldhand::optimize::springs {

struct ExtensionSpringDesign {
  double wire_diameter_m = 0;
  double outer_diameter_m = 0;
  double body_coils = 0;          // N_b
  double initial_tension_n = 0;   // F_i, wound into the coils
  double hook_bend_radius_m = 0;  // r₂; 0 → 2.5·d (C₂ = 5)
  model::WireMaterial material = model::WireMaterial::kMusicWire;

  double mean_diameter_m() const { return outer_diameter_m - wire_diameter_m; }
  double spring_index() const { return mean_diameter_m() / wire_diameter_m; }
  double bend_radius_m() const {
    return hook_bend_radius_m > 0 ? hook_bend_radius_m : 2.5 * wire_diameter_m;
  }
};

struct ExtensionKeys {
  const char* wire = "wire_mm";
  const char* od = "od_mm";
  const char* coils = "coils";
  const char* initial_tension = "initial_tension_n";
  const char* hook_r2 = "hook_r2_mm";
};

// Throws InputError (naming the key) unless d > 0, OD > d, C = D/d > 1 and C ≥ `min_index`
// (torsion.hpp, kMinSpringIndex), coils > 0, F_i ≥ 0 and a valid hook radius, all finite.
void validate(const ExtensionSpringDesign& s, const ExtensionKeys& keys = {},
              double min_index = 1.0);

template <typename T>
T wahl_factor(const T& c) {
  return (4.0 * c - 1.0) / (4.0 * c - 4.0) + 0.615 / c;
}

// Active coils N_b + G/E.
double extension_active_coils(const ExtensionSpringDesign& s);
double extension_rate_n_per_m(const ExtensionSpringDesign& s);

// Body coils N_b that give the target rate (continuous).
double extension_coils_for_rate(double wire_diameter_m, double outer_diameter_m,
                                double target_n_per_m, model::WireMaterial mat,
                                const char* key = "target_n_per_mm");

struct ExtensionAnalysis {
  double active_coils;
  double rate_n_per_m;
  double spring_index;
  double wahl_kw;
  double free_length_m;  // inside the hooks
  double extension_m;    // working extension beyond the free length
  double force_n;        // F_i + k·y
  double tensile_strength_pa;
  double body_stress_pa;
  double body_allowable_pa;
  double hook_bending_factor;  // (K)_A
  double hook_bending_stress_pa;
  double hook_bending_allowable_pa;
  double hook_torsion_factor;  // (K)_B
  double hook_torsion_stress_pa;
  double hook_torsion_allowable_pa;
  double initial_stress_pa;  // uncorrected τ_i = 8·F_i·D/(πd³), as Eq. 10-40 is stated
  double preferred_initial_tension_min_n;
  double preferred_initial_tension_max_n;
  double stress_margin;    // min over body and both hook points of 1 − stress/allowable
  const char* governing;   // "body", "hook_bending" or "hook_torsion"
  double max_extension_m;  // extension at which the governing point reaches its allowable
  bool within_allowable() const { return stress_margin >= 0; }
};

ExtensionAnalysis analyse_extension(const ExtensionSpringDesign& s, double extension_m);

}  // namespace foldhand::optimize::springs
