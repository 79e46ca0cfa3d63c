// Log readers: every supported layout parses to the right SI values (unit factors checked against
// their definitions: 1 kgf = 9.80665 N exactly, 1 lbf = 4.4482216152605 N exactly), and every
// malformed input is refused with an InputError naming file, line and column.
#include <gtest/gtest.h>

#include <string>

#include "calibrate/log_reader.hpp"
#include "model/io/input_error.hpp"

using namespace foldhand;
using namespace foldhand::calibrate;

namespace {

LogStream parse(const std::string& text, ColumnChoice ch = {}, bool need_time = false) {
  return select_columns(parse_table(text, "log.csv"), ch, need_time, true, true, 4095);
}

// Expects an InputError whose line and key are as given and whose message contains `what`.
void expect_error(const std::string& text, int line, const std::string& key,
                  const std::string& what, ColumnChoice ch = {}, bool need_time = false) {
  try {
    parse(text, ch, need_time);
    FAIL() << "no error for:\n" << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "log.csv") << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    if (line > 0) {
      EXPECT_NE(std::string(e.what()).find("log.csv:" + std::to_string(line)), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace

TEST(Reader, CommaHeaderUnitsAndPreamble) {
  const LogStream s =
      parse("\"Results Table 1\"\n\nTime (s),Force (N),ADC\n0,1.5,10\n0.1,2.5,20\n");
  ASSERT_EQ(s.force_n.size(), 2u);
  EXPECT_DOUBLE_EQ(s.force_n[1], 2.5);
  EXPECT_DOUBLE_EQ(s.time_s[1], 0.1);
  ASSERT_EQ(s.adc.size(), 1u);
  EXPECT_EQ(s.adc_names[0], "ADC");
  EXPECT_DOUBLE_EQ(s.adc[0][1], 20);
  EXPECT_EQ(s.lines[0], 4);
}

TEST(Reader, SemicolonDecimalCommaKgfBrackets) {
  const LogStream s = parse("# export\nZeit [s];Load [kgf];ADC\n0,0;1,0;5\n0,5;2,5;7\n");
  EXPECT_DOUBLE_EQ(s.force_n[0], 9.80665);
  EXPECT_DOUBLE_EQ(s.force_n[1], 2.5 * 9.80665);
  EXPECT_DOUBLE_EQ(s.time_s[1], 0.5);
}

TEST(Reader, TabUnitsRowKilonewton) {
  const LogStream s = parse("Time\tForce\tRaw\n(s)\t(kN)\t(counts)\n0\t0.001\t3\n1\t0.002\t4\n");
  EXPECT_DOUBLE_EQ(s.force_n[1], 2.0);
  EXPECT_EQ(s.adc_names[0], "Raw");
}

TEST(Reader, QuotedLbfMilliseconds) {
  const LogStream s =
      parse("\"Time (ms)\",\"Force (lbf)\",\"adc\"\n\"0\",\"1\",\"3\"\n\"500\",\"2\",\"4\"\n");
  EXPECT_DOUBLE_EQ(s.force_n[0], 4.4482216152605);
  EXPECT_DOUBLE_EQ(s.time_s[1], 0.5);
}

TEST(Reader, QuotedDecimalCommaInCommaFileIsOneField) {
  // A quoted field protects its delimiter; with ',' as separator the decimal point is '.'.
  const LogStream s = parse("Force (gf),ADC\n\"1000\",3\n2000,4\n");
  EXPECT_DOUBLE_EQ(s.force_n[0], 9.80665);
}

TEST(Reader, ColumnsByNameAndCrlf) {
  ColumnChoice ch;
  ch.force = "Load B";
  ch.adc = {"ch2"};
  const LogStream s = parse("Load A (N),Load B (N),ch1,ch2\r\n1,2,3,4\r\n5,6,7,8\r\n", ch);
  EXPECT_DOUBLE_EQ(s.force_n[1], 6);
  EXPECT_DOUBLE_EQ(s.adc[0][1], 8);
}

TEST(ReaderErrors, NoHeader) {
  expect_error("1,2,3\n4,5,6\n", 0, "header", "no header row");
}

TEST(ReaderErrors, NoDataRows) {
  expect_error("Force (N),ADC\n# nothing\n", 0, "header", "no header row");
  // A header followed only by a units row and no numbers is no table either.
  expect_error("Force,ADC\n(N),(counts)\n", 0, "header", "no header row");
}

TEST(ReaderErrors, FieldCount) {
  expect_error("Force (N),ADC\n1,2\n3,4,5\n", 3, "", "expected 2 fields");
}

TEST(ReaderErrors, NotANumber) {
  expect_error("Force (N),ADC\n1,2\n3,x4\n", 3, "ADC", "'x4' is not a number");
}

TEST(ReaderErrors, NanRefused) {
  expect_error("Force (N),ADC\n1,2\nnan,4\n", 3, "Force", "not a number");
}

TEST(ReaderErrors, DecimalPointInCommaFileSplitsFields) {
  // "1,5" without quotes in a comma file is two fields: the count check catches it.
  expect_error("Force (N),ADC\n1,2\n1,5,4\n", 3, "", "expected 2 fields");
}

TEST(ReaderErrors, EmptyValue) {
  expect_error("Force (N);ADC\n1;2\n;4\n", 3, "Force", "empty value");
}

TEST(ReaderErrors, UnterminatedQuote) {
  expect_error("Force (N),ADC\n1,2\n\"3,4\n", 3, "", "unterminated quote");
}

TEST(ReaderErrors, DuplicateColumn) {
  expect_error("Force (N),force (kN),ADC\n1,2,3\n", 1, "force", "duplicate column");
}

TEST(ReaderErrors, UnitsRowContradictsHeader) {
  expect_error("Force (N),ADC\n(kN),(counts)\n1,2\n", 2, "Force", "units row says 'kN'");
}

TEST(ReaderErrors, UnknownForceUnit) {
  expect_error("Force (psi),ADC\n1,2\n", 1, "Force", "unknown force unit 'psi'");
}

TEST(ReaderErrors, UnknownTimeUnit) {
  expect_error("Time (h),Force (N),ADC\n1,1,2\n", 1, "Time", "unknown time unit 'h'");
}

TEST(ReaderErrors, ForceWithoutUnit) {
  expect_error("Force,ADC\n1,2\n", 1, "Force", "has no unit");
}

TEST(ReaderErrors, AmbiguousForce) {
  expect_error("Load A (N),Load B (N),ADC\n1,2,3\n", 1, "force", "ambiguous force column");
}

TEST(ReaderErrors, NoForceColumn) {
  expect_error("Time (s),ADC\n1,2\n", 1, "force", "no force column");
}

TEST(ReaderErrors, NoAdcColumn) {
  expect_error("Time (s),Force (N)\n1,2\n", 1, "adc", "no ADC column");
}

TEST(ReaderErrors, NoTimeColumnWhenNeeded) {
  expect_error("Force (N),ADC\n1,2\n", 1, "time", "no time column", {}, true);
}

TEST(ReaderErrors, NamedColumnMissing) {
  ColumnChoice ch;
  ch.force = "Kraft";
  expect_error("Force (N),ADC\n1,2\n", 1, "Kraft", "no force column of that name", ch);
}

TEST(ReaderErrors, TimeNotIncreasing) {
  expect_error("Time (s),Force (N),ADC\n0,1,2\n1,1,2\n1,1,2\n", 4, "Time", "increase strictly");
}

TEST(ReaderErrors, AdcOutOfRange) {
  expect_error("Force (N),ADC\n1,2\n1,5000\n", 3, "ADC", "outside 0…4095");
}

TEST(ReaderErrors, CannotOpen) {
  try {
    read_table("/nonexistent/dir/log.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/log.csv"), std::string::npos);
  }
}

TEST(ReaderErrors, AmbiguousTime) {
  expect_error("Time (s),t_ms (ms),Force (N),ADC\n0,0,1,2\n", 1, "time", "ambiguous time column");
}
