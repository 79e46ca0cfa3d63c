// The calibration JSON and SensorCalibration: the curve against the front-end formula written out
// by hand, byte-exact round trip, and every reader error naming the source and key.
#include <gtest/gtest.h>

#include <cmath>

#include "calibrate/calibration.hpp"
#include "model/io/input_error.hpp"

using namespace foldhand;
using namespace foldhand::calibrate;

namespace {

CalibrationSet sample_set() {
  CalibrationSet set;
  set.tool_version = "0.1.0";
  set.input_files = {"a.csv"};
  set.input_sha256 = {"00ff"};
  set.options = "--model linear";
  set.seed = 7;
  set.has_time_offset = true;
  set.time_offset_s = 1.25;
  set.time_offset_sigma_s = 0.01;
  SensorCalibration s;
  s.sensor = "index_tip";
  s.model = "linear";
  s.parameter_names = {"a_n_per_us", "c_n"};
  s.parameters = {0.15, -0.07};
  s.covariance = Eigen::Matrix2d{{1e-8, -2e-9}, {-2e-9, 4e-6}};
  s.standard_errors = {1e-4, 2e-3};
  s.adc_min = 3;
  s.adc_max = 3900;
  s.adc_saturation = 3960;
  s.full_scale_n = 44.1;
  s.metrics.rmse_n = 0.1;
  s.metrics.samples_used = 1000;
  set.sensors.push_back(s);
  return set;
}

void expect_error(const std::string& text, const std::string& key, const std::string& what) {
  try {
    parse_calibration_json(text, "calib.json");
    FAIL() << "accepted: " << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "calib.json");
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const size_t p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

}  // namespace

TEST(Calibration, LinearForceFromFrontEndFormula) {
  const CalibrationSet set = sample_set();
  const SensorCalibration& s = set.sensors[0];
  // |V_out| = code/4095·3.3 V; G = |V_out|/(|V_ref|·R_F) = |V_out|/(1 V · 10 kΩ), in µS.
  const double code = 2048;
  const double g_us = code / 4095.0 * 3.3 / 10e3 * 1e6;
  EXPECT_NEAR(s.conductance_us(code), g_us, 1e-12);
  EXPECT_NEAR(s.force_n(code), 0.15 * g_us - 0.07, 1e-12);
  // Band: gradient (G, 1), t quantile with 998 dof = 1.9623 (tables).
  const double var = g_us * g_us * 1e-8 + 2 * g_us * -2e-9 + 4e-6;
  EXPECT_NEAR(s.force_band_n(code), 1.9623 * std::sqrt(var), 1e-3 * std::sqrt(var));
}

TEST(Calibration, HysteresisMeanOfBranches) {
  SensorCalibration s = sample_set().sensors[0];
  s.model = "hysteresis";
  s.parameters = {0.1, 0.15, 1e-5, 0.14, -1e-5};
  const double g = s.conductance_us(1000);
  const double load = 0.1 + 0.15 * g + 1e-5 * g * g, unload = 0.1 + 0.14 * g - 1e-5 * g * g;
  EXPECT_NEAR(s.force_branch_n(1000, 1), load, 1e-12);
  EXPECT_NEAR(s.force_branch_n(1000, -1), unload, 1e-12);
  EXPECT_NEAR(s.force_n(1000), 0.5 * (load + unload), 1e-12);
}

TEST(Calibration, JsonRoundTripIsByteExact) {
  const std::string a = calibration_to_json(sample_set());
  const CalibrationSet back = parse_calibration_json(a, "calib.json");
  EXPECT_EQ(calibration_to_json(back), a);
  EXPECT_EQ(back.sensors[0].covariance(0, 1), -2e-9);
  EXPECT_TRUE(back.has_time_offset);
  ASSERT_NE(back.find("index_tip"), nullptr);
  EXPECT_EQ(back.find("nope"), nullptr);
  EXPECT_EQ(a.find("time\""), std::string::npos);  // no timestamps
}

TEST(Calibration, NonFiniteRefusedOnWrite) {
  CalibrationSet set = sample_set();
  set.sensors[0].parameters[0] = std::nan("");
  EXPECT_THROW(calibration_to_json(set), std::runtime_error);
}

TEST(CalibrationErrors, InvalidJsonNamesLine) {
  try {
    parse_calibration_json("{\n  \"schema\": \n}\n", "calib.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3) << e.what();
  }
}

TEST(CalibrationErrors, EachBadKey) {
  const std::string good = calibration_to_json(sample_set());
  expect_error(replace(good, "\"schema\": \"foldhand.calibration/2\"", "\"schema\": \"x/2\""),
               "schema", "expected \"foldhand.calibration/2\" (or the older");
  expect_error(replace(good, "\"model\": \"linear\"", "\"model\": \"spline\""), "sensors[0].model",
               "unknown model 'spline'");
  expect_error(replace(good, "\"model\": \"linear\"", "\"model\": \"poly2\""),
               "sensors[0].parameter_names", "expected 3 names");
  expect_error(replace(good, "\"full_scale_n\": 44.1", "\"full_scale_n\": \"big\""),
               "sensors[0].full_scale_n", "expected a number");
  expect_error(replace(good, "\"sensor\": \"index_tip\",", ""), "sensors[0].sensor",
               "missing required key");
  expect_error(replace(good, "\"min\": 3", "\"min\": 4000"), "sensors[0].adc", "min ≤ max");
  expect_error(replace(good, "\"bits\": 12", "\"bits\": 1.5"), "sensors[0].adc.bits",
               "expected an integer");
  expect_error(
      replace(good, "\"feedback_resistance_ohm\": 10000.0", "\"feedback_resistance_ohm\": -1"),
      "sensors[0].front_end.feedback_resistance_ohm", "positive resistance");
}

TEST(CalibrationErrors, CovarianceShape) {
  CalibrationSet set = sample_set();
  const std::string good = calibration_to_json(set);
  // Drop one column of the first row.
  const size_t p = good.find("\"covariance\"");
  const size_t a = good.find('[', good.find('[', p) + 1);
  const size_t comma = good.find(',', a);
  std::string bad = good.substr(0, a + 1) + good.substr(comma + 1);
  expect_error(bad, "sensors[0].covariance[0]", "expected 2 numbers");
}

TEST(CalibrationErrors, ParameterCountAndDuplicate) {
  CalibrationSet set = sample_set();
  set.sensors[0].parameters.push_back(1.0);
  expect_error(calibration_to_json(set), "sensors[0].parameters", "expected 2 numbers");
  set = sample_set();
  set.sensors.push_back(set.sensors[0]);
  expect_error(calibration_to_json(set), "sensors[1].sensor", "duplicate sensor");
}

TEST(CalibrationErrors, MissingFile) {
  EXPECT_THROW(read_calibration_json("/nonexistent/calib.json"), InputError);
}
