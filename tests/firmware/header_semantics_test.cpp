// What the header's names and numbers mean (issue 15, item 5): no negative force anywhere in a
// table, the sensor's rating and the calibrated range under separate names, identifiers without
// the repeated kind (`thumb_servo` → HAND_SERVO_THUMB) with collisions still refused, every unit
// suffix in use listed in the banner, and per-sensor provenance in comments, covered by
// HAND_PARAMS_SOURCE_HASH.
#include <regex>
#include <set>

#include "firmware_fixture.hpp"
#include "firmware_params/c_identifier.hpp"
#include "firmware_params/force_table.hpp"
#include "model/io/input_error.hpp"
#include "model/io/sha256.hpp"

namespace foldhand::firmware::testing {
namespace {

long long macro(const std::string& text, const std::string& name) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex("#define " + name + " \\(?(-?[0-9]+)\\)?")))
    throw std::runtime_error("macro " + name + " not found");
  return std::stoll(m[1]);
}

FirmwareInputs inputs_with_provenance() {
  FirmwareInputs in = make_inputs(model::default_hand(), false);
  for (size_t i = 0; i < in.calibration.sensors.size(); ++i) {
    auto& c = in.calibration.sensors[i];
    c.date = "2024-05-0" + std::to_string(2 + i);
    c.fit_tool_version = "0.2.0";
    c.metrics.rmse_n = 0.0425 + 0.001 * i;
    c.metrics.rmse_percent_fs = 0.1;
    c.input_files = {"logs/" + c.sensor + ".csv"};
    c.input_sha256 = {io::sha256_hex(c.sensor)};
  }
  return in;
}

TEST(HeaderSemantics, ForcesNeverBelowZero) {
  FirmwareInputs in = make_inputs(model::default_hand(), false);
  // A linear curve 0.5 N below zero at code 0: −0.5 + 0.135·G, zero near G = 3.7 µS (46 counts).
  calibrate::SensorCalibration& c = in.calibration.sensors[0];
  c.parameters = {0.135, -0.5};
  c.full_scale_n = c.force_n(c.adc_max);
  ASSERT_LT(c.force_n(c.adc_min), -0.2);
  const GeneratedHeader g = generate_hand_params_header(in, HeaderOptions{});
  for (size_t s = 0; s < in.hand.sensors.size(); ++s) {
    const ForceTable& t = g.force_tables[s];
    for (int v : t.values_mn) EXPECT_GE(v, 0) << in.hand.sensors[s].name;
    // Every code the firmware can convert: never negative, and within the table error of the
    // curve clamped at 0 (evaluated here from the calibration, not from the table).
    for (int code = 0; code <= 4095; ++code) {
      const int32_t f = interpolate_force_table(t, code);
      ASSERT_GE(f, 0) << in.hand.sensors[s].name << " code " << code;
      const auto& cal = in.calibration.sensors[s];
      const double ref = std::max(0.0, cal.force_n(std::clamp(code, t.adc_min, t.adc_max)));
      EXPECT_LE(std::abs(f / 1000.0 - ref), t.max_error_n + 1e-12);
    }
  }
  EXPECT_TRUE(g.force_tables[0].clamped_below_zero);
  EXPECT_EQ(macro(g.text, "HAND_FT_THUMB_TIP_00_MN"), 0);
  EXPECT_NE(g.text.find("the fitted curve is -"), std::string::npos);
  EXPECT_GT(g.force_tables[0].adc_min, in.calibration.sensors[0].adc_min);
  EXPECT_GE(in.calibration.sensors[0].force_n(g.force_tables[0].adc_min), 0.0);
  EXPECT_LT(in.calibration.sensors[0].force_n(g.force_tables[0].adc_min - 1), 0.0);
  EXPECT_NE(g.text.find("HAND_FT_THUMB_TIP_00_MN >= 0"), std::string::npos);
}

TEST(HeaderSemantics, RatedAndCalibratedRangeHaveTheirOwnNames) {
  const FirmwareInputs in = make_inputs(model::default_hand(), false);
  const std::string t = generate_hand_params_header(in, HeaderOptions{}).text;
  for (size_t s = 0; s < in.hand.sensors.size(); ++s) {
    const std::string P = "HAND_SENSOR_" + c_identifier(in.hand.sensors[s].name);
    EXPECT_EQ(macro(t, P + "_RATED_FULL_SCALE_MN"),
              std::llround(in.hand.sensors[s].full_scale_n * 1000));
    EXPECT_EQ(macro(t, P + "_CALIBRATED_MAX_MN"),
              std::llround(in.calibration.sensors[s].full_scale_n * 1000));
  }
  EXPECT_FALSE(std::regex_search(t, std::regex("TIP_FULL_SCALE_MN")))
      << "the old ambiguous name is back";
}

TEST(HeaderSemantics, IdentifiersWithoutTheRepeatedKind) {
  const FirmwareInputs in = make_inputs(model::default_hand(), false);
  const std::string t = generate_hand_params_header(in, HeaderOptions{}).text;
  EXPECT_NE(t.find("#define HAND_SERVO_THUMB 0"), std::string::npos);
  EXPECT_NE(t.find("#define HAND_SERVO_PALM_PULSE_MIN_US"), std::string::npos);
  EXPECT_NE(t.find("#define HAND_THUMB_SERVO HAND_SERVO_THUMB\n"), std::string::npos);
  EXPECT_EQ(t.find("_SERVO_PULSE"), std::string::npos);
  EXPECT_FALSE(std::regex_search(t, std::regex("HAND_SERVO_[A-Z0-9_]*SERVO")));
  EXPECT_EQ(c_identifier_without_kind("thumb_servo", "SERVO"), "THUMB");
  EXPECT_EQ(c_identifier_without_kind("Servo palm", "SERVO"), "PALM");
  EXPECT_EQ(c_identifier_without_kind("servo", "SERVO"), "SERVO");
  EXPECT_EQ(c_identifier_without_kind("observo", "SERVO"), "OBSERVO");
  // `thumb` next to `thumb_servo` maps to the same identifier: still an input error.
  FirmwareInputs clash = in;
  clash.hand.servos[1].name = "thumb";
  clash.hand.fingers[1].servo = "thumb";
  try {
    generate_hand_params_header(clash, HeaderOptions{});
    FAIL() << "collision accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "servos[1].name");
    EXPECT_NE(std::string(e.what()).find("maps to the C identifier THUMB"), std::string::npos)
        << e.what();
  }
}

TEST(HeaderSemantics, BannerListsEveryUnitSuffixInUse) {
  FirmwareInputs in = make_inputs(model::default_hand(), true);
  const std::string t = generate_hand_params_header(in, HeaderOptions{}).text;
  const std::string banner = t.substr(0, t.find("*/"));
  std::set<std::string> listed;
  const std::regex unit("_([A-Z0-9]+)\\b");
  for (std::sregex_iterator it(banner.begin(), banner.end(), unit), end; it != end; ++it)
    listed.insert((*it)[1]);
  // Words that are no unit: counts, flags, versions, the header guard, and the hand's names.
  std::set<std::string> unitless = {
      "COUNT",  "POINTS", "SHIFT", "DIRECTION", "CHANNEL", "AVAILABLE", "VERSION", "HASH",
      "HASH32", "ROWS",   "FOLDS", "ONE",       "H",       "FINGER",    "SERVO",   "SENSOR"};
  auto words = [&](const std::string& name) {
    std::string id = c_identifier(name);
    for (size_t a = 0, b; a <= id.size(); a = b + 1) {
      b = id.find('_', a);
      if (b == std::string::npos) b = id.size();
      unitless.insert(id.substr(a, b - a));
    }
  };
  for (const auto& s : in.hand.sensors) words(s.name);
  for (const auto& s : in.hand.servos) words(s.name);
  for (const auto& f : in.hand.fingers) words(f.name);
  for (const auto& f : in.hand.palm.frames) words(f.name);
  const std::regex def("#define (HAND_[A-Z0-9_]*[A-Z0-9]) ");
  int units = 0;
  for (std::sregex_iterator it(t.begin(), t.end(), def), end; it != end; ++it) {
    const std::string name = (*it)[1];
    const std::string last = name.substr(name.rfind('_') + 1);
    if (std::regex_match(last, std::regex("[0-9]+"))) continue;  // HAND_PALM_ROW_03, nodes
    if (unitless.count(last)) continue;
    EXPECT_TRUE(listed.count(last)) << name << ": suffix _" << last << " not in the banner";
    ++units;
  }
  EXPECT_GT(units, 50);
  EXPECT_TRUE(listed.count("UN"));
}

TEST(HeaderSemantics, PerSensorProvenanceInCommentsAndInTheHash) {
  const FirmwareInputs in = inputs_with_provenance();
  const GeneratedHeader g = generate_hand_params_header(in, HeaderOptions{});
  for (const auto& c : in.calibration.sensors) {
    EXPECT_NE(g.text.find("fitted on logs of " + c.date), std::string::npos) << c.sensor;
    EXPECT_NE(g.text.find("log " + c.input_files[0] + " sha256 " + c.input_sha256[0]),
              std::string::npos)
        << c.sensor;
    char rmse[32];
    std::snprintf(rmse, sizeof rmse, "RMSE %.1f mN", c.metrics.rmse_n * 1e3);
    EXPECT_NE(g.text.find(rmse), std::string::npos) << c.sensor;
  }
  EXPECT_EQ(generate_hand_params_header(in, HeaderOptions{}).text, g.text);  // byte-identical
  FirmwareInputs d = in;
  d.calibration.sensors[3].date = "2024-06-01";
  EXPECT_NE(generate_hand_params_header(d, HeaderOptions{}).source_hash, g.source_hash);
  FirmwareInputs h = in;
  h.calibration.sensors[1].input_sha256[0] = io::sha256_hex("other log");
  EXPECT_NE(generate_hand_params_header(h, HeaderOptions{}).source_hash, g.source_hash);
}

}  // namespace
}  // namespace foldhand::firmware::testing
