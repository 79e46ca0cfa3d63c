// Palm mechanism: tendon geometry against Eq. 9, equilibrium against its own optimality conditions.
#include <gtest/gtest.h>

#include <cmath>

#include "model/hand/default_hand.hpp"
#include "model/palm/palm_equilibrium.hpp"
#include "model/palm/palm_table.hpp"

using namespace foldhand::model;

namespace {
constexpr double kDeg = M_PI / 180.0;

// The default hand with Eq. 9's assumption: holes aligned at the closed palm.
PalmGeometry eq9_geometry() {
  Hand h = default_hand();
  for (auto& f : h.palm.frames) f.hole_angle_rad = 0;
  return make_palm_geometry(h);
}

double thumb_side_length(const PalmGeometry& g, double phi_index, double phi_thumb) {
  std::vector<double> phi(g.frames.size(), 0.0);
  phi[0] = phi_thumb;  // default frame order: thumb, index, middle, ring, little
  phi[1] = phi_index;
  return tendon_length(g, 0, phi.data());
}
}  // namespace

TEST(PalmGeometry, ReducesToEq9WhenIndexFrameIsClosed) {
  const PalmGeometry g = eq9_geometry();
  for (double phi1 : {0.0, 5.0, 20.0, 39.0}) {
    const double general = thumb_side_length(g, 0.0, phi1 * kDeg);
    const double printed = eq9_printed_length(0.0, phi1 * kDeg, g.d, g.l1, g.b);
    EXPECT_NEAR(general, printed, 1e-15) << "phi1 = " << phi1;
  }
}

TEST(PalmGeometry, ClosedPalmLengthIsStraightThroughAlignedHoles) {
  // All holes on one line parallel to the axis: two segments of length d plus two plates b.
  const PalmGeometry g = eq9_geometry();
  EXPECT_NEAR(thumb_side_length(g, 0, 0), 2 * g.d + 2 * g.b, 1e-15);
}

TEST(PalmGeometry, PrintedEq9DiffersFromGeometryWhenBothFramesOpen) {
  // The index→thumb chord in the plane is l1·|(sin φ1 − sin φ2, cos φ1 − cos φ2)|; Eq. 9 prints
  // sin φ1 in place of sin φ1 − sin φ2. Hand computation of the chord at φ1 = 39°, φ2 = 37°:
  // 2·l1·sin(1°) = 0.698 mm for l1 = 20 mm, so the first segment is √(d² + 0.698²) mm.
  const PalmGeometry g = eq9_geometry();
  const double phi1 = 39 * kDeg, phi2 = 37 * kDeg;
  const double chord = 2 * g.l1 * std::sin(1 * kDeg);
  const double seg1 = std::sqrt(g.d * g.d + chord * chord);
  const double chord2 = 2 * g.l1 * std::sin(phi2 / 2);
  const double seg2 = std::sqrt(g.d * g.d + chord2 * chord2);
  EXPECT_NEAR(thumb_side_length(g, phi2, phi1), seg1 + seg2 + 2 * g.b, 1e-12);
  EXPECT_GT(eq9_printed_length(phi2, phi1, g.d, g.l1, g.b) - (seg1 + seg2 + 2 * g.b), 1e-3);
}

TEST(PalmEquilibrium, RespectsStopsAndTendonLength) {
  const PalmGeometry g = make_palm_geometry(default_hand());
  const double full = full_release(g);
  ASSERT_GT(full, 0);
  const auto closed = closed_tendon_lengths(g);
  for (double f : {0.0, 0.1, 0.3, 0.5, 0.8, 1.0, 1.2}) {
    const PalmEquilibrium eq = solve_palm_equilibrium(g, f * full);
    for (size_t j = 0; j < g.frames.size(); ++j) {
      EXPECT_GE(eq.state.frame_angles[j], g.frames[j].side == 0 ? 0.0 : g.frames[j].min);
      EXPECT_LE(eq.state.frame_angles[j], g.frames[j].side == 0 ? 0.0 : g.frames[j].max);
    }
    for (size_t t = 0; t < g.tendons.size(); ++t) {
      const double len = tendon_length(g, static_cast<int>(t), eq.state.frame_angles.data());
      EXPECT_LE(len, closed[t] + f * full + 1e-9) << "tendon " << t << " at " << f;
      // Complementarity: a tendon is either taut or carries no tension.
      EXPECT_LT(eq.tendon_tension_n[t] * eq.tendon_slack_m[t], 1e-9);
    }
  }
}

TEST(PalmEquilibrium, IsALocalMinimumUnderFeasiblePerturbations) {
  const PalmGeometry g = make_palm_geometry(default_hand());
  const double s = 0.4 * full_release(g);
  const PalmEquilibrium eq = solve_palm_equilibrium(g, s);
  const auto closed = closed_tendon_lengths(g);
  int feasible = 0;
  // Perturb each moving frame and pairs of frames by ±0.2°; every feasible neighbour (stops and
  // tendon lengths respected) must have at least the equilibrium's energy.
  for (size_t a = 0; a < g.moving.size(); ++a)
    for (size_t b = a; b < g.moving.size(); ++b)
      for (double da : {-0.2, 0.2})
        for (double db : {-0.2, 0.0, 0.2}) {
          PalmState p = eq.state;
          p.frame_angles[g.moving[a]] += da * kDeg;
          if (b != a) p.frame_angles[g.moving[b]] += db * kDeg;
          bool ok = true;
          for (int j : g.moving)
            ok = ok && p.frame_angles[j] >= g.frames[j].min && p.frame_angles[j] <= g.frames[j].max;
          for (size_t t = 0; t < g.tendons.size(); ++t)
            ok =
                ok && tendon_length(g, static_cast<int>(t), p.frame_angles.data()) <= closed[t] + s;
          if (!ok) continue;
          ++feasible;
          EXPECT_GE(palm_spring_energy(g, p.frame_angles.data()), eq.energy_j - 1e-12);
        }
  EXPECT_GT(feasible, 0);
}

TEST(PalmEquilibrium, TensionBalancesSpringTorqueOnAFreeFrame) {
  // KKT stationarity for a frame strictly between its stops: ∂E/∂φ_j + T·∂L/∂φ_j = 0, checked
  // with central differences of the energy and the length (independent of the Jet derivatives).
  const PalmGeometry g = make_palm_geometry(default_hand());
  const PalmEquilibrium eq = solve_palm_equilibrium(g, 0.5 * full_release(g));
  int checked = 0;
  for (size_t t = 0; t < g.tendons.size(); ++t) {
    for (size_t k = 1; k < g.tendons[t].route.size(); ++k) {
      const int j = g.tendons[t].route[k];
      const double phi = eq.state.frame_angles[j];
      if (phi <= g.frames[j].min + 1e-6 || phi >= g.frames[j].max - 1e-6) continue;
      const double h = 1e-6;
      PalmState p = eq.state, m = eq.state;
      p.frame_angles[j] += h;
      m.frame_angles[j] -= h;
      const double de = (palm_spring_energy(g, p.frame_angles.data()) -
                         palm_spring_energy(g, m.frame_angles.data())) /
                        (2 * h);
      const double dl = (tendon_length(g, static_cast<int>(t), p.frame_angles.data()) -
                         tendon_length(g, static_cast<int>(t), m.frame_angles.data())) /
                        (2 * h);
      EXPECT_NEAR(de + eq.tendon_tension_n[t] * dl, 0.0, 1e-6 * std::abs(de) + 1e-9);
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
}

TEST(PalmTable, OpensMonotonicallyFromClosedToStops) {
  const Hand h = default_hand();
  const PalmTable table = palm_fold_table(h, 21);
  ASSERT_EQ(table.rows.size(), 21u);
  const PalmGeometry g = make_palm_geometry(h);
  EXPECT_EQ(table.rows.front().servo_angle_rad, 0.0);
  for (size_t j = 0; j < g.frames.size(); ++j) {
    EXPECT_NEAR(table.rows.front().frame_angles_rad[j], g.frames[j].side ? g.frames[j].min : 0,
                1e-6);
    EXPECT_NEAR(table.rows.back().frame_angles_rad[j], g.frames[j].side ? g.frames[j].max : 0,
                1e-6);
  }
  // The total opening grows with release.
  double prev = -1;
  for (const auto& r : table.rows) {
    double sum = 0;
    for (double a : r.frame_angles_rad) sum += a;
    EXPECT_GE(sum, prev - 1e-9);
    prev = sum;
  }
}
