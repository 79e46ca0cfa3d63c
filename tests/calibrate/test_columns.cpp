// Column names as lab scripts and pandas exports write them (issue 15, item 3): units as name
// suffixes in snake and camel case (`force_n`, `Load_kN`, `time_ms`, `loadKgf`), `lbs`; the ADC
// column of a sensor picked by name (`adc_thumb` for `thumb`); malformed lines skipped on request
// and reported with their line numbers. Values are checked against the unit definitions
// (1 kgf = 9.80665 N, 1 lbf = 4.4482216152605 N exactly).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "calibrate/generator.hpp"
#include "calibrate/log_reader.hpp"
#include "calibrate/pipeline.hpp"
#include "model/hand/default_hand.hpp"
#include "model/io/input_error.hpp"

using namespace foldhand;
using namespace foldhand::calibrate;
namespace fs = std::filesystem;

namespace {

LogStream parse(const std::string& text, const ParseOptions& po = {}, bool need_time = true) {
  return select_columns(parse_table(text, "log.csv", po), {}, need_time, true, true, 4095);
}

constexpr double kKgf = 9.80665, kLbf = 4.4482216152605;

}  // namespace

TEST(ColumnUnits, SnakeCaseSuffixes) {
  const LogStream a = parse("time_s,force_n,adc\n0,1.5,10\n0.5,2.5,20\n");
  EXPECT_DOUBLE_EQ(a.time_s[1], 0.5);
  EXPECT_DOUBLE_EQ(a.force_n[1], 2.5);
  const LogStream b = parse("time_ms,Load_kN,ADC\n0,0.001,10\n250,0.002,20\n");
  EXPECT_DOUBLE_EQ(b.time_s[1], 0.25);
  EXPECT_DOUBLE_EQ(b.force_n[1], 2.0);
  const LogStream c = parse("time_min;load_kgf;raw\n0;1;10\n1;2;20\n");
  EXPECT_DOUBLE_EQ(c.time_s[1], 60.0);
  EXPECT_DOUBLE_EQ(c.force_n[1], 2 * kKgf);
  const LogStream d = parse("t_s,force_mN,adc_counts\n0,500,10\n1,1500,20\n");
  EXPECT_DOUBLE_EQ(d.force_n[1], 1.5);
  EXPECT_EQ(d.adc_names[0], "adc");
}

TEST(ColumnUnits, CamelCaseSuffixesAndLbs) {
  const LogStream a = parse("timeMs,forceN,adc\n0,1,10\n100,2,20\n");
  EXPECT_DOUBLE_EQ(a.time_s[1], 0.1);
  EXPECT_DOUBLE_EQ(a.force_n[1], 2);
  const LogStream b = parse("timeS,loadKgf,adc\n0,1,10\n1,3,20\n");
  EXPECT_DOUBLE_EQ(b.force_n[1], 3 * kKgf);
  // `lbs` as a bracketed unit, a suffix, and a whole column name.
  EXPECT_DOUBLE_EQ(parse("Time (s),Force (lbs),ADC\n0,1,2\n1,2,3\n").force_n[1], 2 * kLbf);
  EXPECT_DOUBLE_EQ(parse("time_s,force_lbs,ADC\n0,1,2\n1,2,3\n").force_n[0], kLbf);
  EXPECT_DOUBLE_EQ(parse("time_s,lbs,ADC\n0,1,2\n1,2,3\n").force_n[1], 2 * kLbf);
}

TEST(ColumnUnits, UnitsRowOverridesANameGuessAndNamesStillMatch) {
  // `force_n` in the header but a units row saying kN: the explicit row wins.
  const LogStream a = parse("time_s,force_n,adc\n(s),(kN),(counts)\n0,1,10\n1,2,20\n");
  EXPECT_DOUBLE_EQ(a.force_n[1], 2000.0);
  // --force-col by the full header still finds a suffixed column.
  ColumnChoice ch;
  ch.force = "load_kgf";
  const LogStream b = select_columns(parse_table("load_kgf,other_kgf,adc\n1,2,3\n", "x.csv"), ch,
                                     false, true, true, 4095);
  EXPECT_DOUBLE_EQ(b.force_n[0], kKgf);
  // A name whose suffix is no unit is left alone, and a bare force column is still refused.
  EXPECT_THROW(parse("force_value,adc\n1,2\n", {}, false), InputError);
}

TEST(SensorColumn, SingleSeveralContainingAmbiguous) {
  const std::vector<std::string> hand = {"thumb_tip", "index_tip"};
  LogStream one;
  one.source = "c.csv";
  one.adc_names = {"adc_thumb"};
  EXPECT_EQ(sensor_column(one, "thumb", 1, hand), 0);
  EXPECT_EQ(sensor_column(one, "anything", 1, hand), 0);
  EXPECT_EQ(sensor_column(one, "", 1, hand), 0);
  LogStream mixup = one;
  mixup.adc_names = {"index_tip"};
  EXPECT_THROW(sensor_column(mixup, "thumb_tip", 1, hand), InputError);
  LogStream several = one;
  several.adc_names = {"adc_thumb", "adc_index", "thumb_base_raw"};
  EXPECT_EQ(sensor_column(several, "adc_index", 1, hand), 1);  // exact
  EXPECT_EQ(sensor_column(several, "INDEX", 1, hand), 1);      // contained, case-insensitive
  try {
    sensor_column(several, "thumb", 4, hand);
    FAIL() << "ambiguous accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 4);
    EXPECT_EQ(e.key(), "thumb");
    EXPECT_NE(std::string(e.what()).find("'adc_thumb', 'thumb_base_raw'"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(sensor_column(several, "ring", 1, hand), InputError);
  EXPECT_THROW(sensor_column(several, "", 1, hand), InputError);
}

TEST(SkipBadLines, StrictByDefaultSkippedAndReportedOnRequest) {
  const std::string text =
      "time_s,force_n,adc\n0,1,10\n0.1,1.1,11\nSENSOR TIMEOUT\n0.2,1.2,12\n0.3,x,13\n0.4,1.4,14\n";
  try {
    parse(text);
    FAIL() << "junk accepted by default";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 4);
    EXPECT_NE(std::string(e.what()).find("--skip-bad-lines"), std::string::npos) << e.what();
  }
  ParseOptions po;
  po.skip_bad_lines = true;
  const Table t = parse_table(text, "log.csv", po);
  EXPECT_EQ(t.skipped_lines, (std::vector<int>{4, 6}));
  EXPECT_EQ(t.lines, (std::vector<int>{2, 3, 5, 7}));
  EXPECT_DOUBLE_EQ(t.values[1][3], 1.4);
  const std::string sum = skipped_lines_summary(t);
  EXPECT_NE(sum.find("skipped 2 malformed lines (4, 6)"), std::string::npos) << sum;
  EXPECT_NE(sum.find("line 4"), std::string::npos) << sum;
  EXPECT_EQ(skipped_lines_summary(parse_table("f (N),adc\n1,2\n", "ok.csv", po)), "");
}

// A two-stream pair whose controller log has one ADC column named `adc_thumb`, fitted with the
// sensor named `thumb` (not a hand sensor: the hand's common front end applies).
TEST(SensorColumn, ControllerColumnNamedDifferentlyFitsAsTheSensor) {
  const fs::path d = fs::temp_directory_path() / ("foldhand_cols_" + std::to_string(::getpid()));
  fs::create_directories(d);
  GeneratorOptions g;
  g.sample_rate_hz = 10;
  const TwoStream ts = format_two_stream(g, {"adc_thumb"}, "adc_thumb", 3.0, 10);
  std::ofstream(d / "t.csv") << ts.tester_csv;
  std::ofstream(d / "c.csv") << ts.controller_csv;
  FitRequest r;
  r.tester_log = (d / "t.csv").string();
  r.controller_log = (d / "c.csv").string();
  r.sensor = "thumb";
  r.fit.model = "linear";
  r.preprocess.skip_cycles = 3;
  const CalibrationRun run = run_calibration(r, model::default_hand());
  ASSERT_EQ(run.set.sensors.size(), 1u);
  EXPECT_EQ(run.set.sensors[0].sensor, "thumb");
  ASSERT_EQ(run.alignments.size(), 1u);
  EXPECT_NEAR(run.alignments[0].second.offset_s, 3.0, 3 * run.alignments[0].second.sigma_s + 0.05);
  fs::remove_all(d);
}
