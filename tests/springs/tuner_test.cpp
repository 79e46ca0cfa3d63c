// The spring tuner: exact recovery of a standard spring, the enumeration count, constraints held
// by every proposal, ranking order, and the optimiser's single-spring entry point.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "model/io/input_error.hpp"
#include "optimize/springs/tuner.hpp"
#include "optimize/springs/wire_table.hpp"

namespace sp = foldhand::optimize::springs;
using foldhand::model::WireMaterial;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

sp::TorsionSpace base_space() {
  sp::TorsionSpace s;
  s.max_outer_diameter_m = 6e-3;
  s.max_coils = 6;
  s.working_deflection_rad = 18 * kDeg;
  return s;
}

bool on_grid(double v, double step) {
  const double k = v / step;
  return std::abs(k - std::round(k)) < 1e-6;
}
}  // namespace

TEST(WireTable, AscendingAndHoldsThePapersWires) {
  auto w = sp::standard_wire_diameters_m();
  ASSERT_GE(w.size(), 20u);
  EXPECT_DOUBLE_EQ(w.front(), 0.10e-3);
  EXPECT_DOUBLE_EQ(w.back(), 2.00e-3);
  for (std::size_t i = 1; i < w.size(); ++i) EXPECT_LT(w[i - 1], w[i]);
  auto has = [&](double d) {
    for (double x : w)
      if (std::abs(x - d) < 1e-12) return true;
    return false;
  };
  EXPECT_TRUE(has(0.4e-3));
  EXPECT_TRUE(has(0.7e-3));
}

TEST(TorsionTuner, RecoversThePapersBaseSpring) {
  // Target: the rate of 0.4 × 5 × 3 itself. 0.4 × 2.8 × 5.75 has the same d and D·N (2.4·5.75 =
  // 4.6·3 = 13.8) hence the same rate; it loses on margin because its smaller C gives a larger K_i.
  const double target = sp::torsion_rate_nm_per_rad({0.4e-3, 5e-3, 3});
  const auto r = sp::propose_torsion_springs(target, base_space(), 5);
  ASSERT_EQ(r.proposals.size(), 5u);
  const auto& best = r.proposals.front();
  EXPECT_NEAR(best.design.wire_diameter_m, 0.4e-3, 1e-12);
  EXPECT_NEAR(best.design.outer_diameter_m, 5e-3, 1e-12);
  EXPECT_NEAR(best.design.body_coils, 3.0, 1e-12);
  EXPECT_LT(std::abs(best.rate_error), 1e-12);
}

TEST(TorsionTuner, RecoversThePapersPalmSpring) {
  // Within its safe wind-up (37.6°, see torsion_test) at 30°, in stainless too for the material
  // path.
  sp::TorsionSpace s;
  s.max_outer_diameter_m = 5e-3;
  s.max_coils = 5;
  s.working_deflection_rad = 30 * kDeg;
  // 0.7 × 4.3 × 2.75 has the same d and D·N (3.6·2.75 = 3.3·3 = 9.9), so the same rate, and a
  // larger C (5.14 vs 4.71) hence a smaller K_i and a larger margin: it ranks first. The paper's
  // spring must be the other exact match in the list.
  const double target = sp::torsion_rate_nm_per_rad({0.7e-3, 4e-3, 3});
  const auto r = sp::propose_torsion_springs(target, s, 5);
  ASSERT_FALSE(r.proposals.empty());
  EXPECT_LT(std::abs(r.proposals.front().rate_error), 1e-12);
  bool found = false;
  for (const auto& p : r.proposals) {
    if (std::abs(p.design.wire_diameter_m - 0.7e-3) < 1e-12 &&
        std::abs(p.design.outer_diameter_m - 4e-3) < 1e-12 &&
        std::abs(p.design.body_coils - 3.0) < 1e-12) {
      found = true;
      EXPECT_LT(std::abs(p.rate_error), 1e-12);
      EXPECT_LE(p.analysis.stress_margin, r.proposals.front().analysis.stress_margin);
    }
  }
  EXPECT_TRUE(found);
  auto best = sp::best_torsion_spring(target, s);
  ASSERT_TRUE(best.has_value());
  EXPECT_NEAR(best->design.outer_diameter_m, r.proposals.front().design.outer_diameter_m, 1e-15);

  s.material = WireMaterial::kStainless302;
  s.rate_model = sp::RateModel::kShigley;
  const double t2 = sp::torsion_rate_nm_per_rad(
      {0.6e-3, 4.5e-3, 4.25, 0, 0, WireMaterial::kStainless302}, sp::RateModel::kShigley);
  best = sp::best_torsion_spring(t2, s);
  ASSERT_TRUE(best.has_value());
  EXPECT_LT(std::abs(best->rate_error), 1e-9);
  EXPECT_EQ(best->design.material, WireMaterial::kStainless302);
}

TEST(TorsionTuner, EnumerationCountOnASmallGrid) {
  // One wire (0.4 mm), C ≥ 4 → OD ≥ 5d = 2.0 mm, OD ≤ 5.0 mm on a 0.1 mm grid: 31 diameters;
  // coils 1, 1.25, …, 3: 9 counts → 279 springs considered. With no deflection all are feasible.
  sp::TorsionSpace s;
  s.max_outer_diameter_m = 5e-3;
  s.max_coils = 3;
  s.grid.wires_m = {0.4e-3};
  const auto r = sp::propose_torsion_springs(6e-3, s, 1000);
  EXPECT_EQ(r.considered, 279u);
  EXPECT_EQ(r.feasible, 279u);
  EXPECT_EQ(r.proposals.size(), 279u);
  // The rate is in the list exactly where the formula puts it.
  for (const auto& p : r.proposals)
    EXPECT_DOUBLE_EQ(p.rate_nm_per_rad, sp::torsion_rate_nm_per_rad(p.design));
}

TEST(TorsionTuner, EveryProposalHoldsTheSpaceAndIsRanked) {
  auto s = base_space();
  s.arbor_diameter_m = 2.5e-3;
  s.max_body_length_m = 3e-3;
  s.working_deflection_rad = 60 * kDeg;
  const double target = 6e-3;
  const auto all = sp::propose_torsion_springs(target, s, 100000);
  ASSERT_GT(all.proposals.size(), 10u);
  EXPECT_EQ(all.proposals.size(), all.feasible);
  EXPECT_LT(all.feasible, all.considered);  // the arbor, length and stress cut some
  for (std::size_t i = 0; i < all.proposals.size(); ++i) {
    const auto& p = all.proposals[i];
    EXPECT_LE(p.design.outer_diameter_m, s.max_outer_diameter_m * (1 + 1e-9));
    EXPECT_LE(p.design.body_coils, s.max_coils + 1e-9);
    EXPECT_TRUE(on_grid(p.design.outer_diameter_m, 0.1e-3));
    EXPECT_TRUE(on_grid(p.design.body_coils, 0.25));
    EXPECT_GE(p.analysis.stress_margin, 0);
    EXPECT_GT(*p.analysis.arbor_clearance_m, 0);
    EXPECT_LE(p.analysis.wound_body_length_m, 3e-3 + 1e-12);
    const double c = p.design.spring_index();
    EXPECT_GE(c, 4 - 1e-9);
    EXPECT_LE(c, 16 + 1e-9);
    EXPECT_NEAR(p.rate_error, (p.rate_nm_per_rad - target) / target, 1e-15);
    if (i > 0) {
      EXPECT_LE(std::round(std::abs(all.proposals[i - 1].rate_error) * 1e9),
                std::round(std::abs(p.rate_error) * 1e9));
    }
  }
  // The top 5 of a small request are the first 5 of the full ranking.
  const auto top = sp::propose_torsion_springs(target, s, 5);
  ASSERT_EQ(top.proposals.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_DOUBLE_EQ(top.proposals[i].design.outer_diameter_m,
                     all.proposals[i].design.outer_diameter_m);
    EXPECT_DOUBLE_EQ(top.proposals[i].design.body_coils, all.proposals[i].design.body_coils);
  }
}

TEST(TorsionTuner, ToleranceBandRanksByMargin) {
  auto s = base_space();
  s.grid.rate_tolerance = 0.05;  // 5 % bands
  const auto r = sp::propose_torsion_springs(6e-3, s, 50);
  ASSERT_EQ(r.proposals.size(), 50u);
  for (std::size_t i = 1; i < r.proposals.size(); ++i) {
    const auto& a = r.proposals[i - 1];
    const auto& b = r.proposals[i];
    const double ba = std::floor(std::abs(a.rate_error) / 0.05);
    const double bb = std::floor(std::abs(b.rate_error) / 0.05);
    EXPECT_LE(ba, bb);
    if (ba == bb) {
      EXPECT_GE(a.analysis.stress_margin, b.analysis.stress_margin);
    }
  }
  // There are more than 50 springs within 5 % of 6 N·mm/rad here, so all 50 are in band 0 and the
  // first has the largest margin; strict error order would not put it first.
  EXPECT_EQ(std::floor(std::abs(r.proposals.back().rate_error) / 0.05), 0.0);
}

TEST(TorsionTuner, NothingFitsGivesNullopt) {
  sp::TorsionSpace s;
  s.max_outer_diameter_m = 0.3e-3;  // below 5·d for every standard wire ≥ 0.1 mm except none
  s.max_coils = 3;
  EXPECT_FALSE(sp::best_torsion_spring(6e-3, s).has_value());
  s.max_outer_diameter_m = -1;
  try {
    sp::propose_torsion_springs(6e-3, s);
    FAIL() << "expected InputError";
  } catch (const foldhand::InputError& e) {
    EXPECT_EQ(e.key(), "max_od_mm");
  }
}

TEST(ExtensionTuner, RecoversAStandardSpringAndHoldsTheSpace) {
  sp::ExtensionSpringDesign ref;
  ref.wire_diameter_m = 0.5e-3;
  ref.outer_diameter_m = 4.5e-3;
  ref.body_coils = 10;
  const double target = sp::extension_rate_n_per_m(ref);
  sp::ExtensionSpace s;
  s.max_outer_diameter_m = 6e-3;
  s.max_coils = 20;
  s.working_extension_m = 5e-3;
  s.max_free_length_m = 20e-3;
  const auto r = sp::propose_extension_springs(target, s, 5);
  ASSERT_FALSE(r.proposals.empty());
  const auto& best = r.proposals.front();
  EXPECT_LT(std::abs(best.rate_error), 1e-12);
  // 0.5 × 4.5 × 10 is the only spring on this grid with that exact rate (D³·N_a must match).
  EXPECT_NEAR(best.design.wire_diameter_m, 0.5e-3, 1e-12);
  EXPECT_NEAR(best.design.outer_diameter_m, 4.5e-3, 1e-12);
  EXPECT_NEAR(best.design.body_coils, 10, 1e-12);
  for (const auto& p : r.proposals) {
    EXPECT_GE(p.analysis.stress_margin, 0);
    EXPECT_LE(p.analysis.free_length_m, 20e-3 + 1e-12);
    EXPECT_LE(p.design.outer_diameter_m, 6e-3 * (1 + 1e-9));
  }
  auto one = sp::best_extension_spring(target, s);
  ASSERT_TRUE(one.has_value());
  EXPECT_DOUBLE_EQ(one->design.body_coils, best.design.body_coils);
}
