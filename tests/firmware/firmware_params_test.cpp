// compute_firmware_params, numerically: every value against something it was not computed from —
// the servo map (model/palm/servo_map.hpp) evaluated here, the palm fold table solved here by the
// palm solver, each calibration curve evaluated at every ADC code with the table interpolated here
// in double, the hand's gains read from the hand, and the counts and names of the hand file on the
// suite's variant hands (tests/support/variant_hands.hpp). No header text is parsed.
#include <cmath>

#include "firmware_fixture.hpp"
#include "firmware_params/firmware_params.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/palm/palm_folds.hpp"
#include "model/palm/servo_map.hpp"
#include "tests/support/variant_hands.hpp"

namespace foldhand::firmware::testing {
namespace {

constexpr double kMdegPerRad = 180000.0 / M_PI;
constexpr double kLsb = 1.0 / 65536;

struct Case {
  std::string id;
  model::Hand hand;
};

// The default hand and every variant the suite builds, each loaded back from its hand file.
std::vector<Case> hands() {
  using namespace foldhand::testing;
  std::vector<Case> v = {{"default", model::default_hand()},
                         {"fixed_palm", variant_fixed_palm()},
                         {"no_thumb", variant_no_thumb()},
                         {"thumb_last", variant_thumb_last_little_side()}};
  for (auto& n : folding_variants()) v.push_back({n.id, n.hand});
  for (auto& c : v) c.hand = model::load_hand_file(write_variant(c.hand, "fw_params_" + c.id));
  return v;
}

FirmwareParams params_of(const model::Hand& hand, int palm_rows = HeaderOptions{}.palm_rows,
                         int table_points = 33) {
  HeaderOptions o;
  o.palm_rows = palm_rows;
  o.table_points = table_points;
  return compute_firmware_params(make_inputs(hand, model::palm_folds(hand), palm_rows), o);
}

TEST(FirmwareParams, CountsAndNamesAreTheHandFiles) {
  for (const Case& c : hands()) {
    SCOPED_TRACE(c.id);
    const model::Hand& h = c.hand;
    const FirmwareParams p = params_of(h);
    ASSERT_EQ(p.sensors.size(), h.sensors.size());
    ASSERT_EQ(p.servos.size(), h.servos.size());
    ASSERT_EQ(p.fingers.size(), h.fingers.size());
    for (size_t i = 0; i < h.sensors.size(); ++i) EXPECT_EQ(p.sensors[i].name, h.sensors[i].name);
    for (size_t i = 0; i < h.servos.size(); ++i) EXPECT_EQ(p.servos[i].name, h.servos[i].name);
    for (size_t i = 0; i < h.fingers.size(); ++i) {
      const FingerParams& f = p.fingers[i];
      EXPECT_EQ(f.name, h.fingers[i].name);
      EXPECT_EQ(p.servos[f.servo].name, h.fingers[i].servo);
      if (h.fingers[i].sensor.empty())
        EXPECT_EQ(f.sensor, -1);
      else
        EXPECT_EQ(p.sensors[f.sensor].name, h.fingers[i].sensor);
    }
    // The thumb is the finger named thumb, wherever it sits; without one, no force control.
    int thumb = -1;
    for (size_t i = 0; i < h.fingers.size(); ++i)
      if (h.fingers[i].name == "thumb") thumb = static_cast<int>(i);
    ASSERT_EQ(p.thumb.has_value(), thumb >= 0);
    if (p.thumb) {
      EXPECT_EQ(p.thumb->finger, thumb);
      EXPECT_EQ(p.servos[p.thumb->servo].name, h.fingers[thumb].servo);
      EXPECT_EQ(p.sensors[p.thumb->sensor].name, h.fingers[thumb].sensor);
    }
    // A palm with a servo folds and carries its table, one angle per frame and row.
    EXPECT_EQ(p.palm_folds, !h.palm.servo.empty());
    ASSERT_EQ(p.palm.has_value(), !h.palm.servo.empty());
    if (p.palm) {
      EXPECT_EQ(p.servos[p.palm->servo].name, h.palm.servo);
      ASSERT_EQ(p.palm->frame_names.size(), h.palm.frames.size());
      EXPECT_EQ(p.palm->rows(), 11u);
      EXPECT_EQ(p.palm->angle_mdeg.size(), 11 * h.palm.frames.size());
    } else {
      EXPECT_NE(p.palm_absent_reason.find("does not fold"), std::string::npos);
    }
  }
  EXPECT_FALSE(params_of(foldhand::testing::variant_no_thumb()).thumb);
}

// Winding angle and tendon travel per µs of pulse mean what the servo map says, at many pulses.
TEST(FirmwareParams, ServoAndTendonScalesFollowTheServoMap) {
  for (const Case& c : hands()) {
    SCOPED_TRACE(c.id);
    const FirmwareParams p = params_of(c.hand, 2);
    for (size_t i = 0; i < c.hand.servos.size(); ++i) {
      const model::Servo& s = c.hand.servos[i];
      const ServoParams& o = p.servos[i];
      const model::ServoMap map(s);
      EXPECT_EQ(o.pulse_min_us, std::llround(s.pulse_min_us));
      EXPECT_EQ(o.pulse_max_us, std::llround(s.pulse_max_us));
      EXPECT_EQ(o.direction, map.direction());
      EXPECT_NEAR(o.travel_mdeg, map.travel_rad() * kMdegPerRad, 0.5);
      const double released = o.direction > 0 ? o.pulse_min_us : o.pulse_max_us;
      for (int k = 0; k <= 8; ++k) {
        const double pulse = o.pulse_min_us + k * (o.pulse_max_us - o.pulse_min_us) / 8.0;
        const double wind_mdeg = map.winding_at_pulse_rad(pulse) * kMdegPerRad;
        const double wind_us = std::abs(pulse - released);
        // Q16 rounding: ≤ 2^-17 per µs; the whole-µs ends shift the map by < 0.5 µs.
        EXPECT_NEAR(o.mdeg_per_us_q16 * kLsb * wind_us, wind_mdeg,
                    wind_us * kLsb / 2 + 0.5 * o.travel_mdeg / (o.pulse_max_us - o.pulse_min_us));
        EXPECT_NEAR(o.us_per_deg_q16 * kLsb * wind_mdeg / 1000, wind_us, 0.5 + 1e-3);
      }
    }
    for (size_t i = 0; i < c.hand.fingers.size(); ++i) {
      const model::Finger& f = c.hand.fingers[i];
      const FingerParams& o = p.fingers[i];
      const model::Servo& s = c.hand.servos[c.hand.servo_index(f.servo)];
      const double stroke_um = model::pulley_tendon_m(s.travel_rad, f.tendon_pulley_radius_m) * 1e6;
      EXPECT_NEAR(o.tendon_stroke_um, stroke_um, 0.5);
      EXPECT_NEAR(o.tendon_pulley_radius_um, f.tendon_pulley_radius_m * 1e6, 0.5);
      const double span = s.pulse_max_us - s.pulse_min_us;
      EXPECT_NEAR(o.tendon_um_per_us_q16 * kLsb * span, stroke_um, span * kLsb);
      EXPECT_NEAR(o.us_per_tendon_um_q16 * kLsb * stroke_um, span, stroke_um * kLsb);
    }
  }
}

// The palm rows against a fold table solved here, mapped to pulses by the servo map on the
// header's whole-µs ends; two row counts, both palm-servo directions.
TEST(FirmwareParams, PalmTableIsThePalmSolversMappedByTheServoMap) {
  model::Hand reversed = model::default_hand();
  model::Servo& ps = reversed.servos[reversed.servo_index(reversed.palm.servo)];
  ps.direction = -ps.direction;
  std::vector<Case> cases = {{"default", model::default_hand()},
                             {"palm_direction_reversed", reversed},
                             {"six_fingers", foldhand::testing::variant_six_fingers()}};
  for (const Case& c : cases)
    for (int rows : {5, 11}) {
      SCOPED_TRACE(c.id + ", " + std::to_string(rows) + " rows");
      const FirmwareParams p = params_of(c.hand, rows);
      const model::PalmTable solved = model::palm_fold_table(c.hand, rows);
      ASSERT_TRUE(p.palm);
      const PalmFoldTable& t = *p.palm;
      ASSERT_EQ(t.rows(), solved.rows.size());
      model::Servo ends = c.hand.servos[c.hand.servo_index(c.hand.palm.servo)];
      ends.pulse_min_us = std::round(ends.pulse_min_us);
      ends.pulse_max_us = std::round(ends.pulse_max_us);
      const model::ServoMap map(ends);
      EXPECT_EQ(t.pulse_us[0], map.wound_pulse_us());  // row 0: tendons fully wound
      for (size_t r = 0; r < t.rows(); ++r) {
        const model::PalmTableRow& row = solved.rows[r];
        EXPECT_NEAR(t.pulse_us[r], map.pulse_at_release_us(row.servo_angle_rad), 0.5) << r;
        EXPECT_NEAR(t.release_um[r], row.tendon_release_m * 1e6, 0.5) << r;
        for (size_t f = 0; f < c.hand.palm.frames.size(); ++f)
          EXPECT_NEAR(t.angle(r, f), row.frame_angles_rad[f] * kMdegPerRad, 0.5) << r << "/" << f;
        if (r > 0) {
          EXPECT_LT((t.pulse_us[r] - t.pulse_us[r - 1]) * map.direction(), 0) << r;
        }
      }
    }
}

// Each table, interpolated here in double the way the README states it (nodes at ADC_MIN + i·2^s,
// linear between, clamped to the valid range), against the calibration curve at every code:
// within the error the value declares, and that error is the measured one rounded up to 1 µN.
TEST(FirmwareParams, ForceTablesReproduceTheCalibrationCurve) {
  for (const Case& c : hands())
    for (int points : {17, 33}) {
      SCOPED_TRACE(c.id + ", " + std::to_string(points) + " points");
      const FirmwareInputs in = make_inputs(c.hand, false);
      HeaderOptions o;
      o.table_points = points;
      const FirmwareParams p = compute_firmware_params(in, o);
      for (size_t s = 0; s < c.hand.sensors.size(); ++s) {
        const SensorParams& sp = p.sensors[s];
        const ForceTable& t = sp.table;
        const calibrate::SensorCalibration& cal = *in.calibration.find(c.hand.sensors[s].name);
        ASSERT_EQ(t.values_mn.size(), static_cast<size_t>(points));
        ASSERT_GE(t.adc_min + (points - 1) * (1 << t.shift), t.adc_max);
        double worst_n = 0;
        for (int code = cal.adc_min; code <= cal.adc_max; ++code) {
          const int a = std::clamp(code, t.adc_min, t.adc_max);
          const double x = double(a - t.adc_min) / (1 << t.shift);
          const size_t i = std::min<size_t>(static_cast<size_t>(x), points - 2);
          const double mn =
              t.values_mn[i] + (t.values_mn[i + 1] - t.values_mn[i]) * (x - double(i));
          worst_n = std::max(worst_n, std::abs(mn / 1000 - std::max(0.0, cal.force_n(code))));
        }
        // The C code truncates the interpolation (≤ 1 mN below the line computed here).
        EXPECT_LE(worst_n, sp.table_max_error_un * 1e-6 + 1e-3) << sp.name;
        EXPECT_LE(sp.table_max_error_un * 1e-6, 0.005 * cal.full_scale_n) << sp.name;
        EXPECT_GE(t.values_mn.front(), 0);
        EXPECT_NEAR(sp.rated_full_scale_mn, c.hand.sensors[s].full_scale_n * 1e3, 0.5);
        EXPECT_NEAR(sp.calibrated_max_mn, cal.full_scale_n * 1e3, 0.5);
        // Every cell step times its largest fraction fits the 32-bit product.
        for (size_t k = 0; k + 1 < t.values_mn.size(); ++k)
          EXPECT_LE(int64_t(t.values_mn[k + 1] - t.values_mn[k]), sp.cell_limit_mn);
        EXPECT_LE(sp.cell_limit_mn * ((int64_t(1) << t.shift) - 1), int64_t(4294967295));
      }
    }
}

// Gains, period, clamp and limits from the hand's control block; Q16 within half an LSB.
TEST(FirmwareParams, ThumbGainsAndLimitsAreTheHandsControl) {
  for (const Case& c : hands()) {
    SCOPED_TRACE(c.id);
    const model::Control& ctl = c.hand.control;
    const FirmwareParams p = params_of(c.hand, 2);
    EXPECT_NEAR(p.safety.max_fingertip_force_mn, ctl.max_fingertip_force_n * 1e3, 0.5);
    EXPECT_NEAR(p.safety.max_tendon_tension_mn, ctl.max_tendon_tension_n * 1e3, 0.5);
    if (!p.thumb) continue;
    const ThumbControl& t = *p.thumb;
    EXPECT_NEAR(t.force_setpoint_mn, ctl.thumb_force_setpoint_n * 1e3, 0.5);
    EXPECT_LE(std::abs(t.kp_mdeg_per_mn_q16 * kLsb - ctl.kp_deg_per_n), kLsb / 2);
    EXPECT_LE(std::abs(t.kd_mdeg_s_per_mn_q16 * kLsb - ctl.kd_deg_s_per_n), kLsb / 2);
    EXPECT_LE(
        std::abs(t.kd_per_step_mdeg_per_mn_q16 * kLsb - ctl.kd_deg_s_per_n / ctl.loop_period_s),
        kLsb / 2);
    EXPECT_NEAR(t.loop_period_us, ctl.loop_period_s * 1e6, 0.5);
    EXPECT_NEAR(t.output_clamp_mdeg, ctl.output_clamp_deg * 1e3, 0.5);
    EXPECT_EQ(t.error_limit_mn, 1 << 24);
    EXPECT_LT(p.safety.max_fingertip_force_mn, t.error_limit_mn);
  }
  // The paper's setpoint: 200 g · 9.80665 m/s² = 1961.33 mN.
  EXPECT_EQ(params_of(model::default_hand(), 2).thumb->force_setpoint_mn, 1961);
}

// Pure: the same inputs give an equal value, and the header is the emitted value.
TEST(FirmwareParams, PureAndEmittedAsIs) {
  const FirmwareInputs in = make_inputs(model::default_hand());
  const FirmwareParams a = compute_firmware_params(in, HeaderOptions{});
  EXPECT_TRUE(a == compute_firmware_params(in, HeaderOptions{}));
  EXPECT_EQ(emit_hand_params_header(a), generate_hand_params_header(in, HeaderOptions{}).text);
  FirmwareInputs other = in;
  other.hand.control.kp_deg_per_n *= 2;
  EXPECT_FALSE(a == compute_firmware_params(other, HeaderOptions{}));
}

}  // namespace
}  // namespace foldhand::firmware::testing
