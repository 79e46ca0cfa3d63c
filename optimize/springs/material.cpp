#include "optimize/springs/material.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "model/hand/spring_rate.hpp"
#include "model/io/input_error.hpp"

namespace foldhand::optimize::springs {

const SpringMaterial& spring_material(model::WireMaterial m) {
  // Shigley Table 10-4 (SI column). Music wire A228: 0.10–6.5 mm, m = 0.145, A = 2211 MPa·mm^m.
  // 302 stainless: 0.3–2.5 mm m = 0.146, A = 1867; 2.5–5 mm m = 0.263, A = 2065; 5–10 mm
  // m = 0.478, A = 2911.
  static const SpringMaterial music{model::WireMaterial::kMusicWire,
                                    "music_wire",
                                    "ASTM A228",
                                    {{0.10, 6.5, 2211.0, 0.145}},
                                    0.78,
                                    0.45,
                                    0.40,
                                    0.75};
  static const SpringMaterial stainless{
      model::WireMaterial::kStainless302,
      "stainless_302",
      "AISI 302 (ASTM A313)",
      {{0.3, 2.5, 1867.0, 0.146}, {2.5, 5.0, 2065.0, 0.263}, {5.0, 10.0, 2911.0, 0.478}},
      0.61,
      0.35,
      0.30,
      0.55};
  return m == model::WireMaterial::kStainless302 ? stainless : music;
}

model::WireMaterial parse_wire_material(const std::string& text, const std::string& key) {
  std::string t;
  for (char c : text) t += c == '-' ? '_' : static_cast<char>(std::tolower(c));
  if (t == "music_wire" || t == "a228" || t == "music") return model::WireMaterial::kMusicWire;
  if (t == "stainless_302" || t == "ss302" || t == "302" || t == "stainless")
    return model::WireMaterial::kStainless302;
  throw InputError("command line", 0, key,
                   "unknown wire material '" + text + "' (expected music_wire or stainless_302)");
}

double minimum_tensile_strength_pa(const SpringMaterial& mat, double wire_diameter_m) {
  const double d_mm = wire_diameter_m * 1e3;
  const StrengthFit* fit = &mat.strength.front();
  double d_eval = std::max(d_mm, fit->d_min_mm);
  for (const auto& f : mat.strength) {
    if (d_mm >= f.d_min_mm) fit = &f;
  }
  if (d_mm > mat.strength.back().d_max_mm) {
    throw InputError("", 0, "wire_diameter",
                     std::string("wire diameter ") + std::to_string(d_mm) +
                         " mm is beyond the strength data for " + mat.name + " (max " +
                         std::to_string(mat.strength.back().d_max_mm) + " mm)");
  }
  return fit->a_mpa_mm_m / std::pow(d_eval, fit->m) * 1e6;
}

}  // namespace foldhand::optimize::springs
