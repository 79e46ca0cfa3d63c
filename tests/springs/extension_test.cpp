// Extension-spring formulas against hand arithmetic and Shigley's Example 10-7 (9th ed.).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "model/hand/spring_rate.hpp"
#include "model/io/input_error.hpp"
#include "optimize/springs/extension.hpp"

namespace sp = foldhand::optimize::springs;
using foldhand::model::WireMaterial;

namespace {
sp::ExtensionSpringDesign spring_05_45_10() {
  sp::ExtensionSpringDesign s;
  s.wire_diameter_m = 0.5e-3;
  s.outer_diameter_m = 4.5e-3;
  s.body_coils = 10;
  return s;
}
}  // namespace

TEST(ExtensionRate, HandComputedMusicWire) {
  // d = 0.5, OD = 4.5 → D = 4.0 mm, C = 8; N_a = 10 + G/E = 10 + 79.3/207 = 10.383092;
  // k = G·d⁴/(8·D³·N_a) = 79300·0.0625/(8·64·10.383092) = 4956.25/5316.143 = 0.932302 N/mm.
  const auto s = spring_05_45_10();
  EXPECT_NEAR(sp::extension_active_coils(s), 10.383092, 1e-6);
  EXPECT_NEAR(sp::extension_rate_n_per_m(s) * 1e-3, 0.932302, 1e-6);
}

TEST(ExtensionRate, ShigleyExample10_7) {
  // Shigley 9th ed. Example 10-7 (hard-drawn wire, G = 11.6 Mpsi, E = 28.7 Mpsi): d = 0.035 in,
  // OD = 0.248 in, N_b = 12.17 → N_a = 12.17 + 11.6/28.7 = 12.574; k = 17.91 lbf/in.
  // Our materials are music wire and 302; k is linear in G and ∝ 1/N_a, so evaluate the same
  // geometry with music wire at the book's N_a and scale by G_book/G_music.
  constexpr double kIn = 25.4e-3, kLbfPerIn = 4.448222 / 25.4e-3;
  const double g_music =
      foldhand::model::wire_properties(WireMaterial::kMusicWire).shear_modulus_pa;
  const double ge_music =
      g_music / foldhand::model::wire_properties(WireMaterial::kMusicWire).youngs_modulus_pa;
  sp::ExtensionSpringDesign s;
  s.wire_diameter_m = 0.035 * kIn;
  s.outer_diameter_m = 0.248 * kIn;
  s.body_coils = 12.17 + 11.6 / 28.7 - ge_music;  // so that N_a is the book's 12.574
  EXPECT_NEAR(sp::extension_active_coils(s), 12.574, 1e-3);
  const double k_book_g = sp::extension_rate_n_per_m(s) * (11.6e6 * 6894.757) / g_music;
  EXPECT_NEAR(k_book_g / kLbfPerIn, 17.91, 0.02);
  // Free length (2C − 1 + N_b)·d with the book's N_b: C = 0.213/0.035 = 6.086 →
  // (12.171 − 1 + 12.17)·0.035 = 0.817 in (book value).
  s.body_coils = 12.17;
  EXPECT_NEAR(sp::analyse_extension(s, 0).free_length_m / kIn, 0.817, 0.001);
}

TEST(ExtensionStress, BodyAndHooks) {
  // 0.5 × 4.5 × 10 at 5 mm: F = 0.932302·5 = 4.66151 N.
  // Body: K_W(8) = 31/28 + 0.615/8 = 1.184018; τ = 1.184018·8·4.66151·4/(π·0.125)
  //   = 1.184018·149.168/0.392699 = 449.75 MPa; allowable 0.45·S_ut, S_ut = 2211/0.5^0.145
  //   = 2211·1.105626 = 2444.77 MPa → 1100.15 MPa.
  // Hook A (C₁ = C = 8): (K)_A = (256 − 9)/(4·8·7) = 247/224 = 1.102679;
  //   σ_A = F·[1.102679·16·4/(π·0.125) + 4/(π·0.25)] = 4.66151·(179.709 + 5.09296) = 861.45 MPa;
  //   allowable 0.75·2444.77 = 1833.58 MPa.
  // Hook B (r₂ = 2.5d → C₂ = 5): (K)_B = 19/16 = 1.1875; τ_B = 1.1875·81.487·4.66151 = 451.08 MPa;
  //   allowable 0.40·2444.77 = 977.91 MPa.
  // Force capacities: body 1100.15/(449.75/4.66151) = 11.403 N; A 1833.58/184.802 = 9.9219 N;
  //   B 977.91/(451.08/4.66151) = 10.106 N → hook bending governs, margin 1 − 4.66151/9.9219 =
  //   0.5302, max extension 9.9219/0.932302 = 10.642 mm.
  const auto a = sp::analyse_extension(spring_05_45_10(), 5e-3);
  EXPECT_NEAR(a.force_n, 4.66151, 1e-5);
  EXPECT_NEAR(a.wahl_kw, 1.184018, 1e-6);
  EXPECT_NEAR(a.body_stress_pa * 1e-6, 449.75, 0.02);
  EXPECT_NEAR(a.body_allowable_pa * 1e-6, 1100.15, 0.05);
  EXPECT_NEAR(a.hook_bending_factor, 1.102679, 1e-6);
  EXPECT_NEAR(a.hook_bending_stress_pa * 1e-6, 861.45, 0.05);
  EXPECT_NEAR(a.hook_torsion_factor, 1.1875, 1e-12);
  EXPECT_NEAR(a.hook_torsion_stress_pa * 1e-6, 451.08, 0.05);
  EXPECT_STREQ(a.governing, "hook_bending");
  EXPECT_NEAR(a.stress_margin, 0.5302, 1e-3);
  EXPECT_NEAR(a.max_extension_m * 1e3, 10.642, 0.005);
  EXPECT_TRUE(a.within_allowable());
  // Initial tension adds to the force: F = 2 + 4.66151.
  auto s = spring_05_45_10();
  s.initial_tension_n = 2.0;
  EXPECT_NEAR(sp::analyse_extension(s, 5e-3).force_n, 6.66151, 1e-5);
}

TEST(ExtensionStress, PreferredInitialTension) {
  // C = 8: τ_i = 231/e^{0.84} ± 6.9·(4 − 5/6.5) = 99.73 ± 22.29 MPa → 77.44…122.02 MPa;
  // F_i = τ_i·π d³/(8D) = τ_i·0.392699/32 = τ_i·0.0122718 → 0.9503…1.4974 N.
  const auto a = sp::analyse_extension(spring_05_45_10(), 0);
  EXPECT_NEAR(a.preferred_initial_tension_min_n, 0.9503, 1e-3);
  EXPECT_NEAR(a.preferred_initial_tension_max_n, 1.4974, 1e-3);
}

TEST(ExtensionInverse, CoilsRoundTrip) {
  // N_b = k(N_a = 1)/target − G/E; at 0.932302 N/mm that is 10 body coils.
  EXPECT_NEAR(sp::extension_coils_for_rate(0.5e-3, 4.5e-3, 932.302, WireMaterial::kMusicWire), 10.0,
              1e-4);
  for (double target : {50.0, 300.0, 2000.0}) {
    sp::ExtensionSpringDesign s;
    s.wire_diameter_m = 0.6e-3;
    s.outer_diameter_m = 5e-3;
    s.material = WireMaterial::kStainless302;
    s.body_coils = sp::extension_coils_for_rate(0.6e-3, 5e-3, target, s.material);
    EXPECT_NEAR(sp::extension_rate_n_per_m(s), target, target * 1e-12);
  }
}

TEST(ExtensionValidate, BadGeometryNamesTheKey) {
  auto key_of = [](sp::ExtensionSpringDesign s) -> std::string {
    try {
      sp::validate(s);
    } catch (const foldhand::InputError& e) {
      return e.key();
    }
    return "";
  };
  auto s = spring_05_45_10();
  EXPECT_EQ(key_of(s), "");
  s.wire_diameter_m = -1e-3;
  EXPECT_EQ(key_of(s), "wire_mm");
  s = spring_05_45_10();
  s.outer_diameter_m = 0.4e-3;
  EXPECT_EQ(key_of(s), "od_mm");
  s = spring_05_45_10();
  s.initial_tension_n = -1;
  EXPECT_EQ(key_of(s), "initial_tension_n");
  s = spring_05_45_10();
  s.body_coils = -2;
  EXPECT_EQ(key_of(s), "coils");
}
