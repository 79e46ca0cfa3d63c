#pragma once
// Spring-wire strength data for the tuner: minimum tensile strength S_ut = A / d^m and the
// fractions of S_ut allowed in each kind of spring. The moduli E and G are not repeated here: they
// come from model/hand/spring_rate.hpp (`model::wire_properties`), the same numbers the hand model
// uses.
//
// Sources (README.md beside this file):
//  - A, m: Shigley's Mechanical Engineering Design (Budynas & Nisbett, 9th ed.), Table 10-4,
//    SI column (A in MPa·mm^m, d in mm).
//  - Torsion springs, static: S_y = 0.78 S_ut for music wire and cold-drawn carbon steel,
//    0.61 S_ut for austenitic stainless steel (Shigley Eq. 10-57).
//  - Extension springs, static, as a fraction of S_ut (Shigley Table 10-7): body in torsion 0.45
//    (music wire; the table gives 45–50 %, we take the low end) / 0.35 (austenitic stainless); end
//    in torsion 0.40 / 0.30; end in bending 0.75 / 0.55.
#include <string>
#include <vector>

#include "model/hand/hand.hpp"

namespace foldhand::optimize::springs {

// One diameter range of the fit S_ut = A / d^m (d in mm, A in MPa·mm^m).
struct StrengthFit {
  double d_min_mm;
  double d_max_mm;
  double a_mpa_mm_m;
  double m;
};

struct SpringMaterial {
  model::WireMaterial id;
  const char* name;                   // "music_wire", "stainless_302" (model::wire_material_name)
  const char* standard;               // "ASTM A228", "AISI 302"
  std::vector<StrengthFit> strength;  // ascending, contiguous diameter ranges
  double torsion_yield_fraction;      // bending allowable of a torsion spring / S_ut (static)
  double extension_body_fraction;     // body shear allowable of an extension spring / S_ut
  double extension_hook_torsion_fraction;  // hook shear at the bend (point B) / S_ut
  double extension_hook_bending_fraction;  // hook bending at the loop (point A) / S_ut
};

const SpringMaterial& spring_material(model::WireMaterial m);

// "music_wire" | "stainless_302" (also accepts "music-wire", "a228", "stainless-302", "ss302").
// Throws InputError naming `key` otherwise.
model::WireMaterial parse_wire_material(const std::string& text, const std::string& key);

// Minimum tensile strength in Pa for wire diameter d (m). Below the fit's smallest diameter the
// value at that diameter is used (strength rises as d falls, so this is conservative); above the
// largest, InputError (extrapolating would overstate the strength).
double minimum_tensile_strength_pa(const SpringMaterial& mat, double wire_diameter_m);

}  // namespace foldhand::optimize::springs
