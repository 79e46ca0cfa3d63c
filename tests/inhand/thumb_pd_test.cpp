// The thumb PD reference (model/control/thumb_pd.hpp) against the law written out by hand
// (Fig. 7: Δu = clamp(k_p e + k_d (e − e_prev)/T_s, ±clamp), no derivative on the first period),
// for double and ceres::Jet, and its integral action on a linear plant (closed-form fixed point).
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>

#include "model/control/thumb_pd.hpp"
#include "model/hand/default_hand.hpp"

namespace ctl = foldhand::model::control;

namespace {

ctl::ThumbPd law() {
  ctl::ThumbPd pd;
  pd.setpoint = 2.0;
  pd.kp = 0.3;
  pd.kd = 0.001;
  pd.period_s = 0.01;
  pd.output_clamp = 3.0;
  return pd;
}

}  // namespace

TEST(ThumbPd, StepsFollowTheIncrementalLaw) {
  const ctl::ThumbPd pd = law();
  ctl::ThumbPdState<double> s;
  // First period: proportional only (no derivative kick), e = 2 − 0.5.
  EXPECT_NEAR(ctl::thumb_pd_step(pd, 0.5, s), 0.3 * 1.5, 1e-15);
  // Second: e = 2 − 1.2 = 0.8, de/dt = (0.8 − 1.5)/0.01 = −70.
  EXPECT_NEAR(ctl::thumb_pd_step(pd, 1.2, s), 0.3 * 0.8 + 0.001 * -70.0, 1e-15);
  // Third, clamped: e = 2 − 30 = −28 → 0.3·(−28) + 0.001·(−2880) = −11.28 → −3.
  EXPECT_DOUBLE_EQ(ctl::thumb_pd_step(pd, 30.0, s), -3.0);
  EXPECT_DOUBLE_EQ(s.prev_error, -28.0);
  // No period: the derivative term is left out.
  ctl::ThumbPd p0 = pd;
  p0.period_s = 0;
  ctl::ThumbPdState<double> s0;
  ctl::thumb_pd_step(p0, 0.5, s0);
  EXPECT_NEAR(ctl::thumb_pd_step(p0, 1.2, s0), 0.3 * 0.8, 1e-15);
}

TEST(ThumbPd, ErrorLimitCapsTheError) {
  ctl::ThumbPd pd = law();
  pd.error_limit = 1.0;
  pd.output_clamp = 100;
  ctl::ThumbPdState<double> s;
  EXPECT_NEAR(ctl::thumb_pd_step(pd, -50.0, s), 0.3 * 1.0, 1e-15);  // e = 52 → 1
  EXPECT_DOUBLE_EQ(s.prev_error, 1.0);
  EXPECT_NEAR(ctl::thumb_pd_step(pd, 50.0, s), 0.3 * -1.0 + 0.001 * -2.0 / 0.01, 1e-15);
}

TEST(ThumbPd, JetDerivativeIsTheLoopGain) {
  // dΔu/dF = −(k_p + k_d/T_s) when primed and unclamped, −k_p on the first period, 0 at the clamp.
  using J = ceres::Jet<double, 1>;
  const ctl::ThumbPd pd = law();
  ctl::ThumbPdState<J> first;
  EXPECT_NEAR(ctl::thumb_pd_step(pd, J(1.9, 0), first).v[0], -0.3, 1e-15);
  // Primed by a constant reading, the derivative of the second step is the full loop gain.
  ctl::ThumbPdState<J> s;
  ctl::thumb_pd_step(pd, J(1.9), s);
  const J u2 = ctl::thumb_pd_step(pd, J(1.95, 0), s);
  EXPECT_NEAR(u2.v[0], -(0.3 + 0.001 / 0.01), 1e-12);
  ctl::ThumbPdState<double> sd;
  ctl::thumb_pd_step(pd, 1.9, sd);
  EXPECT_DOUBLE_EQ(u2.a, ctl::thumb_pd_step(pd, 1.95, sd));
  EXPECT_EQ(ctl::thumb_pd_step(pd, J(100.0, 0), s).v[0], 0.0);
}

TEST(ThumbPd, IntegralActionSettlesOnALinearPlant) {
  // Plant F = g·u (g = 1.4 N/deg, the tripod's, model/inhand/README.md): the incremental law is
  // an integrator, so the force settles at the setpoint (the hand's gains put the closed-loop
  // poles at 0.59 and −0.24 for this plant, README "Control gains").
  const ctl::ThumbPd pd = ctl::thumb_pd_from_control(foldhand::model::default_hand().control);
  ASSERT_GT(pd.setpoint, 0);
  ctl::ThumbPdState<double> s;
  double u = 0;
  for (int k = 0; k < 400; ++k) u += ctl::thumb_pd_step(pd, 1.4 * u, s);
  EXPECT_NEAR(1.4 * u, pd.setpoint, 1e-9 * pd.setpoint);
}
