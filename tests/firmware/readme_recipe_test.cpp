// The README recipe "Calibrate a hand and build its firmware" (calibrate/README.md), run exactly
// as written: the test writes five per-sensor logs (two days, five layouts: unit suffixes, an ADC
// column named `adc_thumb`, kN with a units row, lbf in ms with a junk line skipped), extracts the
// shell block, runs it with the built CLI first on PATH, and checks the outcome against
// independent values: each sensor's curve against the generator's truth, each log's SHA-256
// computed here, the dates given. Then `calibrate check` and `firmware` on the same files: the
// same reasons, on the default hand and on a three-finger hand.
#include <gtest/gtest.h>

#include <regex>

#include "../support/variant_hands.hpp"
#include "calibrate/calibration.hpp"
#include "calibrate/generator.hpp"
#include "firmware_fixture.hpp"
#include "model/io/sha256.hpp"

namespace foldhand::firmware::testing {
namespace {

namespace fs = std::filesystem;
using calibrate::GeneratorOptions;
using calibrate::LogFormat;

std::string recipe_block() {
  const std::string md = read_text(std::string(FOLDHAND_SOURCE_DIR) + "/calibrate/README.md");
  const size_t h = md.find("\n## Calibrate a hand and build its firmware\n");
  if (h == std::string::npos) return "";
  const size_t a = md.find("```sh\n", h);
  const size_t b = md.find("\n```\n", a);
  if (a == std::string::npos || b == std::string::npos) return "";
  return md.substr(a + 6, b - a - 6) + "\n";
}

// A generated record in `f`, with the header line replaced by `header` when given.
std::string log_text(std::uint64_t seed, const LogFormat& f, const std::string& header = "") {
  GeneratorOptions g;
  g.seed = seed;
  g.sample_rate_hz = 10;
  std::string t = calibrate::format_single_log(calibrate::generate_record(g), f);
  if (!header.empty()) {
    const size_t pre = f.preamble.size();
    size_t start = 0;
    for (size_t i = 0; i < pre; ++i) start = t.find('\n', start) + 1;
    t.replace(start, t.find('\n', start) - start, header);
  }
  return t;
}

struct Log {
  std::string sensor, path, date;
  std::uint64_t seed;
};
const std::vector<Log> kLogs = {{"thumb_tip", "logs/day1/thumb.csv", "2024-05-02", 11},
                                {"index_tip", "logs/day1/index.csv", "2024-05-02", 12},
                                {"middle_tip", "logs/day2/middle.csv", "2024-05-06", 13},
                                {"ring_tip", "logs/day2/ring.tsv", "2024-05-06", 14},
                                {"little_tip", "logs/day2/little.csv", "2024-05-06", 15}};

class ReadmeRecipe : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(scratch_dir("recipe"));
    const std::string d = *dir_;
    fs::create_directories(d + "/logs/day1");
    fs::create_directories(d + "/logs/day2");
    fs::create_directories(d + "/bin");
    fs::create_symlink(FOLDHAND_CLI, d + "/bin/foldhand");
    // thumb: pandas-style snake-case units, ADC column named `adc_thumb`.
    write_text(d + "/" + kLogs[0].path, log_text(11, LogFormat{}, "time_s,force_n,adc_thumb"));
    // index: the Instron layout with a preamble.
    LogFormat instron;
    instron.preamble = {"\"Results Table 1\"", ""};
    write_text(d + "/" + kLogs[1].path, log_text(12, instron));
    // middle: ms and kN as name suffixes.
    LogFormat kn;
    kn.force_unit = "kN";
    kn.time_unit = "ms";
    write_text(d + "/" + kLogs[2].path, log_text(13, kn, "time_ms,Load_kN,raw"));
    // ring: tab separated, units row.
    LogFormat tab;
    tab.delimiter = '\t';
    tab.units_row = true;
    tab.force_unit = "kgf";
    write_text(d + "/" + kLogs[3].path, log_text(14, tab));
    // little: camel-case names, lbf (as `lbs`).
    LogFormat lbf;
    lbf.force_unit = "lbf";
    std::string little = log_text(15, lbf, "timeS,forceLbs,adc");
    const size_t row40 = [&] {
      size_t p = 0;
      for (int i = 0; i < 40; ++i) p = little.find('\n', p) + 1;
      return p;
    }();
    little.insert(row40, "controller reset\n");  // line 41: skipped by --skip-bad-lines
    write_text(d + "/" + kLogs[4].path, little);
    write_text(d + "/recipe.sh", recipe_block());
    rc_ = run("cd '" + d + "' && PATH=\"$PWD/bin:$PATH\" bash -euo pipefail recipe.sh", log_);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete log_;
  }
  static std::string* dir_;
  static std::string* log_;
  static int rc_;
  static std::string cli(const std::string& args, int* rc) {
    std::string out;
    *rc = run("cd '" + *dir_ + "' && '" + FOLDHAND_CLI + "' " + args, &out);
    return out;
  }
};
std::string* ReadmeRecipe::dir_ = nullptr;
std::string* ReadmeRecipe::log_ = new std::string;
int ReadmeRecipe::rc_ = -1;

TEST_F(ReadmeRecipe, RunsAsWrittenAndBuildsForCortexM3) {
  ASSERT_FALSE(recipe_block().empty()) << "recipe section or its ```sh block missing";
  ASSERT_EQ(rc_, 0) << *log_;
  EXPECT_TRUE(fs::exists(*dir_ + "/use_header.o"));
  EXPECT_NE(log_->find("logs/day2/little.csv: skipped 1 malformed line (41)"), std::string::npos)
      << *log_;
  const std::string h = read_text(*dir_ + "/hand_params.h");
  EXPECT_NE(h.find("#define HAND_SENSOR_COUNT 5"), std::string::npos);
}

TEST_F(ReadmeRecipe, MergedCalibrationKeepsDatesHashesAndTheTruth) {
  ASSERT_EQ(rc_, 0) << *log_;
  const calibrate::CalibrationSet set = calibrate::read_calibration_json(*dir_ + "/calib.json");
  ASSERT_EQ(set.sensors.size(), 5u);
  GeneratorOptions truth;
  truth.sample_rate_hz = 10;
  for (size_t i = 0; i < kLogs.size(); ++i) {
    const calibrate::SensorCalibration& c = set.sensors[i];
    EXPECT_EQ(c.sensor, kLogs[i].sensor);  // the hand's order
    EXPECT_EQ(c.date, kLogs[i].date);
    ASSERT_EQ(c.input_files.size(), 1u);
    EXPECT_EQ(c.input_files[0], kLogs[i].path);
    EXPECT_EQ(c.input_sha256[0], io::sha256_hex(read_text(*dir_ + "/" + kLogs[i].path)));
    // Every layout was read in the right units: mid-range within 2 % FS of the generator's curve.
    const double mid = 0.5 * (c.adc_min + c.adc_max);
    EXPECT_NEAR(c.force_n(mid), calibrate::generator_truth_force_n(truth, mid),
                0.02 * truth.full_scale_n)
        << c.sensor;
  }
  EXPECT_EQ(set.input_files, (std::vector<std::string>{"day1.json", "day2.json"}));
}

TEST_F(ReadmeRecipe, CheckAndFirmwareRefuseWithTheSameReasons) {
  ASSERT_EQ(rc_, 0) << *log_;
  int rc = 0;
  // Day 1 alone misses three sensors.
  const std::string check = cli("calibrate check day1.json --hand hand.yaml", &rc);
  EXPECT_EQ(rc, 2) << check;
  const std::string fw =
      cli("firmware --hand hand.yaml --calib day1.json --out day1.h --no-palm", &rc);
  EXPECT_EQ(rc, 2) << fw;
  EXPECT_FALSE(fs::exists(*dir_ + "/day1.h"));
  for (const char* s : {"middle_tip", "ring_tip", "little_tip"}) {
    const std::string reason = "'" + std::string(s) + "': no calibration for sensor '" + s + "'";
    EXPECT_NE(check.find(reason), std::string::npos) << check;
    EXPECT_NE(fw.find(reason), std::string::npos) << fw;
    EXPECT_NE(check.find(std::string(s) + " missing"), std::string::npos) << check;
  }
  // Stale: day 1 is 5 days old on 2024-05-07, day 2 one day.
  const std::string stale =
      cli("calibrate check calib.json --hand hand.yaml --max-age-days 3 --today 2024-05-07", &rc);
  EXPECT_EQ(rc, 2) << stale;
  EXPECT_NE(stale.find("thumb_tip stale 2024-05-02 5"), std::string::npos) << stale;
  EXPECT_NE(stale.find("middle_tip covered 2024-05-06 1"), std::string::npos) << stale;
  const std::string fw_stale =
      cli("firmware --hand hand.yaml --calib calib.json --out s.h --no-palm --max-age-days 3 "
          "--today 2024-05-07",
          &rc);
  EXPECT_EQ(rc, 2) << fw_stale;
  EXPECT_NE(fw_stale.find("'thumb_tip': stale: fitted on logs of 2024-05-02, 5 days ago"),
            std::string::npos)
      << fw_stale;
  cli("calibrate check calib.json --hand hand.yaml --max-age-days 5 --today 2024-05-07", &rc);
  EXPECT_EQ(rc, 0);
  // Another front end: the hand's thumb read with a 10-bit ADC.
  model::Hand ten = model::load_hand_file(*dir_ + "/hand.yaml");
  ten.sensors[0].front_end.adc_bits = 10;
  write_text(*dir_ + "/hand10.yaml", model::hand_to_yaml(ten));
  const std::string fe = cli("calibrate check calib.json --hand hand10.yaml", &rc);
  EXPECT_EQ(rc, 2) << fe;
  EXPECT_NE(fe.find("thumb_tip front_end"), std::string::npos) << fe;
}

TEST_F(ReadmeRecipe, AThreeFingerHandIsCoveredAndGetsItsHeader) {
  ASSERT_EQ(rc_, 0) << *log_;
  write_text(*dir_ + "/three.yaml",
             model::hand_to_yaml(foldhand::testing::variant_three_fingers()));
  int rc = 0;
  const std::string check = cli("calibrate check calib.json --hand three.yaml", &rc);
  EXPECT_EQ(rc, 0) << check;
  EXPECT_NE(check.find("ring_tip extra"), std::string::npos) << check;
  EXPECT_NE(check.find("little_tip extra"), std::string::npos) << check;
  const std::string fw = cli("firmware --hand three.yaml --calib calib.json --out three.h", &rc);
  ASSERT_EQ(rc, 0) << fw;
  EXPECT_NE(fw.find("calibration of 'ring_tip' ignored"), std::string::npos) << fw;
  const std::string h = read_text(*dir_ + "/three.h");
  EXPECT_NE(h.find("#define HAND_SENSOR_COUNT 3"), std::string::npos);
  std::string log;
  EXPECT_EQ(compile_against(h, kArmCc + " -O2", "#include \"hand_params.h\"\n", &log), 0) << log;
}

TEST_F(ReadmeRecipe, EvalRefusesCodesTheAdcCannotProduce) {
  ASSERT_EQ(rc_, 0) << *log_;
  int rc = 0;
  const std::string bad = cli("calibrate eval calib.json --sensor thumb_tip --adc 70000", &rc);
  EXPECT_EQ(rc, 2) << bad;
  EXPECT_NE(bad.find("outside 0…4095"), std::string::npos) << bad;
  cli("calibrate eval calib.json --sensor thumb_tip --adc -1", &rc);
  EXPECT_EQ(rc, 2);
  cli("calibrate eval calib.json --sensor thumb_tip --adc 0 4095", &rc);
  EXPECT_EQ(rc, 0);
}

}  // namespace
}  // namespace foldhand::firmware::testing
