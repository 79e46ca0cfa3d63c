// Torsion-spring formulas against hand arithmetic (written out in the comments) and against
// Shigley's Example 10-8 (9th ed.). Units in the arithmetic: mm, N, MPa (= N/mm²), N·mm.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "model/hand/spring_rate.hpp"
#include "model/io/input_error.hpp"
#include "optimize/springs/extension.hpp"
#include "optimize/springs/material.hpp"
#include "optimize/springs/torsion.hpp"

namespace sp = foldhand::optimize::springs;
using foldhand::model::WireMaterial;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
sp::TorsionSpringDesign base_spring() {
  return {0.4e-3, 5e-3, 3, 0, 0, WireMaterial::kMusicWire};
}
sp::TorsionSpringDesign palm_spring() {
  return {0.7e-3, 4e-3, 3, 0, 0, WireMaterial::kMusicWire};
}
}  // namespace

TEST(TorsionRate, PaperBaseSpringIdealAndShigley) {
  // 0.4 × 5 × 3, music wire E = 207 000 MPa, D = 5 − 0.4 = 4.6 mm.
  // ideal: E·d⁴/(64·D·N) = 207000·0.0256 / (64·4.6·3) = 5299.2 / 883.2 = 6.000 N·mm/rad.
  // Shigley: d⁴E/(10.8·D·N) = 5299.2 / 149.04 = 35.556 N·mm/turn → /2π = 5.6588 N·mm/rad.
  const auto r = sp::torsion_rates(base_spring());
  EXPECT_NEAR(r.ideal_nm_per_rad * 1e3, 6.000, 1e-9);
  EXPECT_NEAR(r.shigley_nm_per_turn * 1e3, 35.5556, 1e-4);
  EXPECT_NEAR(r.shigley_nm_per_rad * 1e3, 5.65884, 1e-5);
  // MODEL-NOTES §1 quotes ≈ 6.0 and ≈ 5.7.
  EXPECT_NEAR(r.ideal_nm_per_rad * 1e3, 6.0, 0.05);
  EXPECT_NEAR(r.shigley_nm_per_rad * 1e3, 5.7, 0.05);
  EXPECT_DOUBLE_EQ(r.active_coils, 3.0);
}

TEST(TorsionRate, PaperPalmSpringIdealAndShigley) {
  // 0.7 × 4 × 3: D = 3.3 mm, d⁴ = 0.2401 mm⁴, E·d⁴ = 49 700.7 N·mm².
  // ideal: 49700.7 / (64·3.3·3 = 633.6) = 78.442 N·mm/rad;
  // Shigley: 49700.7 / (10.8·3.3·3 = 106.92) = 464.84 N·mm/turn → 73.982 N·mm/rad.
  const auto r = sp::torsion_rates(palm_spring());
  EXPECT_NEAR(r.ideal_nm_per_rad * 1e3, 78.4418, 1e-3);
  EXPECT_NEAR(r.shigley_nm_per_rad * 1e3, 73.9816, 1e-3);
  EXPECT_NEAR(r.ideal_nm_per_rad * 1e3, 78, 0.5);
  EXPECT_NEAR(r.shigley_nm_per_rad * 1e3, 74, 0.5);
}

TEST(TorsionRate, IdealIsTheHandModelsRate) {
  // The tuner must agree with the hand model, which reads the same geometry.
  auto g = sp::to_geometry(palm_spring(), 60 * kDeg);
  EXPECT_DOUBLE_EQ(sp::torsion_rate_nm_per_rad(palm_spring()),
                   foldhand::model::torsion_rate_nm_per_rad(g));
  auto back = sp::from_geometry(g);
  EXPECT_DOUBLE_EQ(back.body_coils, 3.0);
  EXPECT_DOUBLE_EQ(back.outer_diameter_m, 4e-3);
}

TEST(TorsionRate, ShigleyLegsAddEndCoils) {
  // Legs 10 + 15 mm on the base spring: N_e = 25/(3π·4.6) = 25/43.354 = 0.57665 turns,
  // N_a = 3.57665; k' = 5299.2/(10.8·4.6·3.57665) = 5299.2/177.688 = 29.823 N·mm/turn
  // → 4.7465 N·mm/rad. The ideal form ignores legs (stays 6.000).
  auto s = base_spring();
  s.leg1_m = 10e-3;
  s.leg2_m = 15e-3;
  const auto r = sp::torsion_rates(s);
  EXPECT_NEAR(r.end_coils, 0.57665, 1e-5);
  EXPECT_NEAR(r.shigley_nm_per_turn * 1e3, 29.823, 1e-3);
  EXPECT_NEAR(r.shigley_nm_per_rad * 1e3, 4.7465, 1e-4);
  EXPECT_NEAR(r.ideal_nm_per_rad * 1e3, 6.0, 1e-9);
}

TEST(Wahl, FactorsAtIndexTen) {
  // K_i = (4·100 − 10 − 1)/(4·10·9) = 389/360 = 1.080556;
  // K_W = 39/36 + 0.615/10 = 1.083333 + 0.0615 = 1.144833.
  EXPECT_NEAR(sp::wahl_inner_factor(10.0), 389.0 / 360.0, 1e-15);
  EXPECT_NEAR(sp::wahl_inner_factor(10.0), 1.080556, 1e-6);
  EXPECT_NEAR(sp::wahl_factor(10.0), 1.144833, 1e-6);
}

TEST(Strength, MinimumTensileStrengthFromTable10_4) {
  // Music wire 0.4 mm: 2211/0.4^0.145 = 2211·e^{0.145·0.91629} = 2211·1.14209 = 2525.2 MPa.
  // 302 stainless 0.4 mm: 1867/0.4^0.146 = 1867·1.14314 = 2134.2 MPa.
  const auto& mw = sp::spring_material(WireMaterial::kMusicWire);
  const auto& ss = sp::spring_material(WireMaterial::kStainless302);
  EXPECT_NEAR(sp::minimum_tensile_strength_pa(mw, 0.4e-3) * 1e-6, 2525.2, 0.1);
  EXPECT_NEAR(sp::minimum_tensile_strength_pa(ss, 0.4e-3) * 1e-6, 2134.2, 0.1);
  // Stainless below its fitted range (0.3 mm) takes the 0.3 mm value: 1867/0.3^0.146.
  EXPECT_NEAR(sp::minimum_tensile_strength_pa(ss, 0.2e-3),
              sp::minimum_tensile_strength_pa(ss, 0.3e-3), 1e-6);
  // Stainless 3 mm uses the 2.5–5 mm fit: 2065/3^0.263 = 2065/e^{0.263·1.098612} = 2065/1.335008
  // = 1546.8 MPa.
  EXPECT_NEAR(sp::minimum_tensile_strength_pa(ss, 3e-3) * 1e-6, 1546.8, 0.1);
  EXPECT_THROW(sp::minimum_tensile_strength_pa(mw, 7e-3), foldhand::InputError);
}

TEST(TorsionStress, BaseSpringAtEighteenDegrees) {
  // M = 6.000 N·mm/rad · (18° = 0.314159 rad) = 1.88496 N·mm; C = 4.6/0.4 = 11.5;
  // K_i = (4·132.25 − 11.5 − 1)/(4·11.5·10.5) = 516.5/483 = 1.069358;
  // σ = K_i·32·M/(π·0.064) = 1.069358·60.3186/0.201062 = 320.81 MPa.
  // allowable 0.78·2525.17 = 1969.63 MPa → margin 1 − 320.81/1969.63 = 0.8371;
  // θ_max = 18°·1969.63/320.81 = 110.51°.
  // D' = 4.6·3/(3 + 18/360) = 13.8/3.05 = 4.5246 mm; inner 4.1246 mm; arbor 3 mm → 1.1246 mm.
  const auto a = sp::analyse_torsion(base_spring(), 18 * kDeg, sp::RateModel::kIdeal, 3e-3);
  EXPECT_NEAR(a.spring_index, 11.5, 1e-12);
  EXPECT_NEAR(a.wahl_ki, 1.069358, 1e-6);
  EXPECT_NEAR(a.moment_nm * 1e3, 1.88496, 1e-5);
  EXPECT_NEAR(a.stress_pa * 1e-6, 320.81, 0.01);
  EXPECT_NEAR(a.allowable_pa * 1e-6, 1969.63, 0.05);
  EXPECT_NEAR(a.stress_margin, 0.8371, 1e-4);
  EXPECT_TRUE(a.within_allowable());
  EXPECT_NEAR(a.max_deflection_rad / kDeg, 110.51, 0.01);
  EXPECT_NEAR(a.wound_mean_diameter_m * 1e3, 4.52459, 1e-5);
  EXPECT_NEAR(*a.arbor_clearance_m * 1e3, 1.12459, 1e-5);
  EXPECT_TRUE(a.fits_arbor);
  // A 4.2 mm arbor binds the wound coil (4.1246 mm inside).
  EXPECT_FALSE(
      sp::analyse_torsion(base_spring(), 18 * kDeg, sp::RateModel::kIdeal, 4.2e-3).fits_arbor);
  // Deflection sign does not matter (loaded in the winding sense).
  EXPECT_DOUBLE_EQ(sp::analyse_torsion(base_spring(), -18 * kDeg).stress_pa, a.stress_pa);
}

TEST(TorsionStress, PalmSpringWoundSixtyDegreesExceedsYield) {
  // The default hand leaves the palm spring unloaded at 60° of opening, so the adducted palm winds
  // it 60°: M = 78.442·1.047198 = 82.144 N·mm; C = 4.7143, K_i = 1.187646;
  // σ = 1.187646·32·82.144/(π·0.343) = 2897.1 MPa > 0.78·2328.36 = 1816.1 MPa.
  // Safe wind-up: 60°·1816.1/2897.1 = 37.61°.
  const auto a = sp::analyse_torsion(palm_spring(), 60 * kDeg);
  EXPECT_NEAR(a.stress_pa * 1e-6, 2897.1, 0.2);
  EXPECT_NEAR(a.allowable_pa * 1e-6, 1816.1, 0.1);
  EXPECT_FALSE(a.within_allowable());
  EXPECT_NEAR(a.max_deflection_rad / kDeg, 37.61, 0.01);
}

TEST(TorsionStress, ShigleyExample10_8MaximumStaticTorque) {
  // Shigley 9th ed. Example 10-8: music wire d = 0.072 in, OD = 19/32 in, 4.25 body turns.
  // D = 0.52175 in, C = 7.2465, K_i = 1.1145; S_ut = 201/0.072^0.145 = 294.4 kpsi,
  // S_y = 0.78 S_ut = 229.6 kpsi, M_max = π d³ S_y/(32 K_i) = 7.546 lbf·in (book value; our
  // arithmetic with the book's rounded inputs gives 7.549). Our A (2211 MPa·mm^m, SI column)
  // differs from 201 kpsi·in^m converted (2215) by 0.2 %, so compare to 0.5 %.
  constexpr double kIn = 25.4e-3, kLbfIn = 0.1129848;
  sp::TorsionSpringDesign s{0.072 * kIn, 19.0 / 32.0 * kIn, 4.25, 0, 0, WireMaterial::kMusicWire};
  const auto a = sp::analyse_torsion(s, 10 * kDeg);
  EXPECT_NEAR(a.spring_index, 7.2465, 1e-3);
  EXPECT_NEAR(a.wahl_ki, 1.1145, 1e-4);
  EXPECT_NEAR(a.tensile_strength_pa / 6.894757e6, 294.4, 294.4 * 0.005);
  const double m_max = a.rates.ideal_nm_per_rad * a.max_deflection_rad;  // σ = allowable here
  EXPECT_NEAR(m_max / kLbfIn, 7.546, 7.546 * 0.005);
}

TEST(TorsionInverse, CoilsAndWireRoundTrip) {
  // Ideal: N = E·d⁴/(64·D·k) = 5299.2/(64·4.6·6.0) = 3.000 exactly.
  EXPECT_NEAR(sp::torsion_coils_for_rate(0.4e-3, 5e-3, 6.0e-3, WireMaterial::kMusicWire), 3.0,
              1e-12);
  EXPECT_NEAR(sp::torsion_wire_for_rate(5e-3, 3, 6.0e-3, WireMaterial::kMusicWire), 0.4e-3, 1e-11);
  // Shigley with legs: coils for a rate, then the rate of those coils.
  for (double target : {1e-3, 4.0e-3, 20e-3}) {
    const double n = sp::torsion_coils_for_rate(0.5e-3, 5e-3, target, WireMaterial::kStainless302,
                                                sp::RateModel::kShigley, 8e-3, 12e-3);
    sp::TorsionSpringDesign s{0.5e-3, 5e-3, n, 8e-3, 12e-3, WireMaterial::kStainless302};
    EXPECT_NEAR(sp::torsion_rate_nm_per_rad(s, sp::RateModel::kShigley), target, target * 1e-12);
    const double d = sp::torsion_wire_for_rate(5e-3, n, target, WireMaterial::kStainless302,
                                               sp::RateModel::kShigley, 8e-3, 12e-3);
    EXPECT_NEAR(d, 0.5e-3, 1e-11);
  }
  // Legs alone softer than the target: no positive body-coil count.
  EXPECT_THROW(sp::torsion_coils_for_rate(0.4e-3, 5e-3, 50.0, WireMaterial::kMusicWire,
                                          sp::RateModel::kShigley, 500e-3, 500e-3),
               foldhand::InputError);
}

TEST(TorsionValidate, BadGeometryNamesTheKey) {
  auto key_of = [](const sp::TorsionSpringDesign& s) -> std::string {
    try {
      sp::validate(s);
    } catch (const foldhand::InputError& e) {
      return e.key();
    }
    return "";
  };
  EXPECT_EQ(key_of({-0.4e-3, 5e-3, 3}), "wire_mm");
  EXPECT_EQ(key_of({0.4e-3, 0.4e-3, 3}), "od_mm");
  EXPECT_EQ(key_of({0.4e-3, 0.3e-3, 3}), "od_mm");
  EXPECT_EQ(key_of({0.4e-3, 5e-3, 0}), "coils");
  EXPECT_EQ(key_of({0.4e-3, 5e-3, 3, -1e-3}), "leg1_mm");
  EXPECT_EQ(key_of({NAN, 5e-3, 3}), "wire_mm");
  EXPECT_EQ(key_of(base_spring()), "");
}

// Spring index floor (torsion.hpp, kMinSpringIndex = 4 after Shigley §10-2 / SMI): validate
// always refuses C ≤ 1 (no bore; Wahl's K_i singular or negative) and, when asked, C below the
// floor; the paper's springs (C = 11.5 and 4.71) pass it.
TEST(TorsionValidate, SpringIndexBelowTheFloorIsRefused) {
  auto refused = [](const sp::TorsionSpringDesign& s, double min_index) {
    try {
      sp::validate(s, {}, min_index);
    } catch (const foldhand::InputError& e) {
      EXPECT_EQ(e.key(), "od_mm");
      return true;
    }
    return false;
  };
  const sp::TorsionSpringDesign c_two_thirds{3e-3, 5e-3, 3};  // D = 2 mm, C = 0.667
  EXPECT_TRUE(refused(c_two_thirds, 1.0));
  // Why: there K_i = (4·4/9 − 2/3 − 1)/(4·(2/3)·(−1/3)) = −0.125, a negative stress factor.
  EXPECT_NEAR(sp::wahl_inner_factor(c_two_thirds.spring_index()), -0.125, 1e-12);
  EXPECT_TRUE(refused({1e-3, 2e-3, 3}, 1.0));       // C = 1 exactly
  EXPECT_FALSE(refused({0.8e-3, 3.5e-3, 3}, 1.0));  // C = 3.375
  EXPECT_TRUE(refused({0.8e-3, 3.5e-3, 3}, sp::kMinSpringIndex));
  EXPECT_FALSE(refused({0.8e-3, 4.0e-3, 3}, sp::kMinSpringIndex));  // C = 4 exactly
  EXPECT_FALSE(refused(base_spring(), sp::kMinSpringIndex));
  EXPECT_FALSE(refused(palm_spring(), sp::kMinSpringIndex));
  EXPECT_THROW(sp::analyse_torsion(c_two_thirds, 0.1), foldhand::InputError);
}
