#pragma once
// Spring rates from wire geometry. The ideal helical torsion spring (bending of the coiled wire):
//   k = E·d⁴ / (64·D·N),  D = OD − d the mean coil diameter, N the active coils;
// the helical extension spring (torsion of the wire):
//   k = G·d⁴ / (8·D³·Nₐ).
// MODEL-NOTES §1: the paper's 0.4×5×3×60 base spring gives ≈ 6.0 N·mm/rad, the 0.7×4×3×60 palm
// spring ≈ 78 N·mm/rad (music wire, E ≈ 207 GPa).
#include <string>

#include "model/hand/hand.hpp"

namespace foldhand::model::inline hand {

struct WireProperties {
  double youngs_modulus_pa;
  double shear_modulus_pa;
};

// Moduli: music wire ASTM A228 (E 207 GPa, G 79.3 GPa); stainless 302 (E 193 GPa, G 69.0 GPa),
// Shigley's Mechanical Engineering Design, Table 10-5.
inline WireProperties wire_properties(WireMaterial m) {
  switch (m) {
    case WireMaterial::kStainless302:
      return {193e9, 69.0e9};
    case WireMaterial::kMusicWire:
    default:
      return {207e9, 79.3e9};
  }
}

inline const char* wire_material_name(WireMaterial m) {
  return m == WireMaterial::kStainless302 ? "stainless_302" : "music_wire";
}

// Ideal torsion-spring rate in N·m/rad; the total coil count is taken as active (straight legs).
inline double torsion_rate_nm_per_rad(const TorsionSpringGeometry& g) {
  const double e = wire_properties(g.material).youngs_modulus_pa;
  const double d = g.wire_diameter_m;
  const double mean_d = g.outer_diameter_m - g.wire_diameter_m;
  return e * d * d * d * d / (64.0 * mean_d * g.total_coils);
}

// Ideal extension-spring rate in N/m.
inline double extension_rate_n_per_m(double wire_diameter_m, double outer_diameter_m,
                                     double active_coils, WireMaterial m) {
  const double g = wire_properties(m).shear_modulus_pa;
  const double d = wire_diameter_m;
  const double mean_d = outer_diameter_m - wire_diameter_m;
  return g * d * d * d * d / (8.0 * mean_d * mean_d * mean_d * active_coils);
}

}  // namespace foldhand::model::inline hand
