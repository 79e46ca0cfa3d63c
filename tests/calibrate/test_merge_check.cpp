// Whole-hand calibration (issue 15, items 1–2) in the library: per-sensor provenance in the JSON
// (schema 2, schema 1 still read), `merge` refusing duplicates and front-end conflicts unless told
// which wins, and the coverage check that `calibrate check` and `firmware` share.
#include <gtest/gtest.h>

#include "../support/variant_hands.hpp"
#include "calibrate/coverage.hpp"
#include "calibrate/dates.hpp"
#include "calibrate/merge.hpp"
#include "model/hand/default_hand.hpp"
#include "model/io/input_error.hpp"
#include "model/io/sha256.hpp"

using namespace foldhand;
using namespace foldhand::calibrate;

namespace {

SensorCalibration sensor(const std::string& name, const std::string& date, double a = 0.15) {
  SensorCalibration s;
  s.sensor = name;
  s.model = "linear";
  s.parameter_names = {"a_n_per_us", "c_n"};
  s.parameters = {a, -0.07};
  s.covariance = Eigen::Matrix2d{{1e-8, 0}, {0, 4e-6}};
  s.standard_errors = {1e-4, 2e-3};
  s.adc_min = 3;
  s.adc_max = 3900;
  s.adc_saturation = 3960;
  s.full_scale_n = 44.1;
  s.metrics.samples_used = 1000;
  s.date = date;
  s.fit_tool_version = "0.2.0";
  s.fit_options = "--model linear";
  s.input_files = {name + ".csv"};
  s.input_sha256 = {io::sha256_hex(name + date)};
  return s;
}

MergeInput input(const std::string& source, std::vector<SensorCalibration> sensors) {
  MergeInput in;
  in.source = source;
  in.set.tool_version = "0.2.0";
  in.set.sensors = std::move(sensors);
  in.sha256 = io::sha256_hex(calibration_to_json(in.set));
  return in;
}

template <typename F>
void expect_input_error(F f, const std::string& key, const std::string& what) {
  try {
    f();
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Dates, CalendarArithmetic) {
  EXPECT_EQ(parse_date_days("1970-01-01"), 0);
  EXPECT_EQ(parse_date_days("2000-03-01").value() - parse_date_days("2000-02-28").value(), 2);
  EXPECT_EQ(parse_date_days("1900-03-01").value() - parse_date_days("1900-02-28").value(), 1);
  EXPECT_EQ(parse_date_days("2025-01-01").value() - parse_date_days("2024-01-01").value(), 366);
  for (const char* bad :
       {"2024-02-30", "2023-02-29", "2024-13-01", "24-01-01", "2024/01/01", "2024-01-1", ""})
    EXPECT_FALSE(valid_date(bad)) << bad;
}

TEST(CalibrationJson, PerSensorProvenanceRoundTripsAndSchema1IsRead) {
  CalibrationSet set;
  set.tool_version = "0.2.0";
  set.sensors = {sensor("thumb_tip", "2024-05-01"), sensor("index_tip", "")};
  set.sensors[0].has_time_offset = true;
  set.sensors[0].time_offset_s = 7.25;
  set.sensors[0].time_offset_sigma_s = 0.02;
  const std::string text = calibration_to_json(set);
  EXPECT_NE(text.find("\"schema\": \"foldhand.calibration/2\""), std::string::npos);
  const CalibrationSet back = parse_calibration_json(text, "c.json");
  EXPECT_EQ(calibration_to_json(back), text);
  EXPECT_EQ(back.sensors[0].date, "2024-05-01");
  EXPECT_EQ(back.sensors[1].date, "");
  EXPECT_EQ(back.sensors[0].input_sha256, set.sensors[0].input_sha256);
  EXPECT_DOUBLE_EQ(back.sensors[0].time_offset_s, 7.25);
  EXPECT_FALSE(back.sensors[1].has_time_offset);
  // A bad date and a bad hash are named by key path.
  std::string bad = text;
  bad.replace(bad.find("2024-05-01"), 10, "2024-02-31");
  expect_input_error([&] { parse_calibration_json(bad, "c.json"); }, "sensors[0].provenance.date",
                     "YYYY-MM-DD");
  // Schema 1 (no per-sensor provenance): every sensor gets the file's inputs, undated.
  std::string v1 = text;
  v1.replace(v1.find("calibration/2"), 13, "calibration/1");
  for (size_t p; (p = v1.find(",\n      \"provenance\"")) != std::string::npos;) {
    const size_t end = v1.find("\n      }", p);
    v1.erase(p, end + 8 - p);
  }
  ASSERT_EQ(v1.find("provenance"), std::string::npos) << v1;
  CalibrationSet with_inputs = parse_calibration_json(v1, "old.json");
  EXPECT_EQ(with_inputs.sensors.size(), 2u);
  EXPECT_EQ(with_inputs.sensors[0].date, "");
  EXPECT_EQ(with_inputs.sensors[0].fit_tool_version, "0.2.0");
}

TEST(Merge, UnionKeepsEachSensorsProvenance) {
  const auto a =
      input("day1.json", {sensor("thumb_tip", "2024-05-01"), sensor("index_tip", "2024-05-01")});
  const auto b =
      input("day2.json", {sensor("middle_tip", "2024-05-02"), sensor("ring_tip", "2024-05-02"),
                          sensor("little_tip", "2024-05-02")});
  MergeOptions o;
  o.options_text = "merge day1.json day2.json";
  const MergeResult r = merge_calibrations({a, b}, o);
  ASSERT_EQ(r.set.sensors.size(), 5u);
  EXPECT_EQ(r.set.sensors[2].sensor, "middle_tip");
  EXPECT_EQ(r.set.sensors[2].date, "2024-05-02");
  EXPECT_EQ(r.set.sensors[0].input_sha256, a.set.sensors[0].input_sha256);
  EXPECT_EQ(r.set.input_files, (std::vector<std::string>{"day1.json", "day2.json"}));
  EXPECT_EQ(r.set.input_sha256[1], b.sha256);
  EXPECT_FALSE(r.set.has_fit);
  // The merged file reads back, and without a run-level fit block.
  const std::string text = calibration_to_json(r.set);
  EXPECT_EQ(text.find("\"fit\""), std::string::npos);
  EXPECT_EQ(calibration_to_json(parse_calibration_json(text, "m.json")), text);
  // With the hand: hand order whatever the input order.
  const model::Hand hand = model::default_hand();
  o.hand = &hand;
  const MergeResult h = merge_calibrations({b, a}, o);
  for (size_t i = 0; i < hand.sensors.size(); ++i)
    EXPECT_EQ(h.set.sensors[i].sensor, hand.sensors[i].name);
}

TEST(Merge, DuplicatesNeedToBeToldWhichWins) {
  const auto a = input("a.json", {sensor("thumb_tip", "2024-05-01", 0.15)});
  const auto b = input("b.json", {sensor("thumb_tip", "2024-05-03", 0.16)});
  expect_input_error(
      [&] {
        merge_calibrations({a, b}, {});
      },
      "thumb_tip",
      "calibrated in several files (a.json (dated 2024-05-01), b.json (dated "
      "2024-05-03)); say which copy wins");
  MergeOptions pa;
  pa.prefer = {"a.json"};
  EXPECT_DOUBLE_EQ(merge_calibrations({a, b}, pa).set.sensors[0].parameters[0], 0.15);
  MergeOptions pb;
  pb.prefer = {"b.json", "a.json"};
  EXPECT_DOUBLE_EQ(merge_calibrations({a, b}, pb).set.sensors[0].parameters[0], 0.16);
  MergeOptions newest;
  newest.prefer_newest = true;
  const MergeResult n = merge_calibrations({a, b}, newest);
  EXPECT_EQ(n.set.sensors[0].date, "2024-05-03");
  EXPECT_EQ(n.notes.size(), 1u);
  // newest needs dates; a preferred file naming no input is refused (the library names its own
  // key, `prefer`; the CLI says --prefer: tests/cli/flag_errors_test.cpp).
  const auto u = input("u.json", {sensor("thumb_tip", "", 0.17)});
  expect_input_error(
      [&] {
        merge_calibrations({a, u}, newest);
      },
      "sensors[thumb_tip].provenance.date", "undated");
  MergeOptions stray;
  stray.prefer = {"c.json"};
  expect_input_error([&] { merge_calibrations({a, b}, stray); }, "prefer", "not one of");
  // The same calibration twice is no conflict.
  EXPECT_EQ(merge_calibrations({a, a}, {}).set.sensors.size(), 1u);
}

TEST(Merge, ConflictingFrontEndsAreRefused) {
  SensorCalibration other = sensor("index_tip", "2024-05-02");
  other.feedback_resistance_ohm = 22e3;
  const auto a = input("a.json", {sensor("thumb_tip", "2024-05-01")});
  const auto b = input("b.json", {other});
  expect_input_error(
      [&] {
        merge_calibrations({a, b}, {});
      },
      "sensors[index_tip].front_end", "another front end");
  // Against a hand whose index sensor does have that front end, it is accepted; against the
  // default hand it is refused.
  model::Hand hand = model::default_hand();
  MergeOptions o;
  o.hand = &hand;
  o.hand_source = "hand.yaml";
  expect_input_error(
      [&] {
        merge_calibrations({a, b}, o);
      },
      "sensors[index_tip].front_end", "hand.yaml");
  hand.sensors[static_cast<size_t>(hand.sensor_index("index_tip"))]
      .front_end.feedback_resistance_ohm = 22e3;
  EXPECT_EQ(merge_calibrations({a, b}, o).set.sensors.size(), 2u);
}

TEST(Coverage, CoveredMissingFrontEndStaleUndatedExtra) {
  const model::Hand hand = model::default_hand();
  CalibrationSet set;
  for (const auto& s : hand.sensors) set.sensors.push_back(sensor(s.name, "2024-05-01"));
  CoverageOptions opt;
  opt.today_days = parse_date_days("2024-05-31").value();
  CoverageReport r = check_coverage(hand, "hand.yaml", set, opt);
  EXPECT_TRUE(r.accepted());
  EXPECT_EQ(r.sensors[0].age_days, 30);
  EXPECT_NO_THROW(require_coverage(r, "c.json"));
  // The age limit: 30 days is within 30, not within 29.
  opt.max_age_days = 30;
  EXPECT_TRUE(check_coverage(hand, "hand.yaml", set, opt).accepted());
  opt.max_age_days = 29;
  r = check_coverage(hand, "hand.yaml", set, opt);
  EXPECT_FALSE(r.accepted());
  EXPECT_EQ(r.sensors[0].status, CoverageStatus::kStale);
  // Missing, another front end, undated, extra.
  CalibrationSet bad = set;
  bad.sensors.erase(bad.sensors.begin() + 3);  // ring_tip
  bad.sensors[1].adc_bits = 10;                // index_tip
  bad.sensors[2].adc_reference_v = 5.0;        // middle_tip
  bad.sensors[0].date = "";                    // thumb_tip
  bad.sensors.push_back(sensor("spare", "2024-05-01"));
  opt.max_age_days = 60;
  r = check_coverage(hand, "hand.yaml", bad, opt);
  EXPECT_EQ(r.sensors[0].status, CoverageStatus::kUndated);
  EXPECT_EQ(r.sensors[1].status, CoverageStatus::kFrontEnd);
  EXPECT_EQ(r.sensors[2].status, CoverageStatus::kFrontEnd);
  EXPECT_EQ(r.sensors[3].status, CoverageStatus::kMissing);
  EXPECT_EQ(r.sensors[4].status, CoverageStatus::kCovered);
  EXPECT_EQ(r.extra, (std::vector<std::string>{"spare"}));
  expect_input_error([&] { require_coverage(r, "c.json"); }, "sensors[thumb_tip].provenance.date",
                     "4 sensors not usable");
  // Without an age limit an undated calibration is fine.
  opt.max_age_days = -1;
  EXPECT_EQ(check_coverage(hand, "hand.yaml", bad, opt).sensors[0].status,
            CoverageStatus::kCovered);
}

TEST(Coverage, AHandWithThreeFingersNeedsOnlyItsSensors) {
  const model::Hand hand = foldhand::testing::variant_three_fingers();
  ASSERT_EQ(hand.sensors.size(), 3u);
  CalibrationSet set;
  for (const auto& s : hand.sensors) set.sensors.push_back(sensor(s.name, "2024-05-01"));
  CoverageOptions opt;
  EXPECT_TRUE(check_coverage(hand, "three.yaml", set, opt).accepted());
  // The five-finger hand is not covered by it.
  const CoverageReport five = check_coverage(model::default_hand(), "<default hand>", set, opt);
  EXPECT_FALSE(five.accepted());
  EXPECT_EQ(five.sensors[3].status, CoverageStatus::kMissing);
}
