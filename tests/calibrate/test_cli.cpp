// The CLI end to end on generated example logs: every format fits, eval prints the force list in
// JSON matching the library's evaluation of the written file, the two-stream pair recovers the
// generator's clock offset, bad input exits 2 with file:line, plots are PNGs, output is
// deterministic.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "calibrate/calibration.hpp"
#include "calibrate/generator.hpp"

namespace fs = std::filesystem;
using namespace foldhand::calibrate;

namespace {

struct CliRun {
  int code;
  std::string out, err;
};

CliRun run(const std::string& args, const fs::path& dir) {
  const fs::path o = dir / "stdout.txt", e = dir / "stderr.txt";
  const std::string cmd =
      std::string(FOLDHAND_CLI) + " " + args + " > '" + o.string() + "' 2> '" + e.string() + "'";
  const int rc = std::system(cmd.c_str());
  auto slurp = [](const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(o), slurp(e)};
}

class CalibrateCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("foldhand_calib_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    const CliRun g = run("calibrate generate --out '" + dir_.string() + "' --seed 3", dir_);
    ASSERT_EQ(g.code, 0) << g.err;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
};
fs::path CalibrateCli::dir_;

}  // namespace

TEST_F(CalibrateCli, EveryFormatFitsAndAgreesWithTruth) {
  GeneratorOptions truth;
  truth.sample_rate_hz = 10;
  for (const char* f : {"instron_n_comma.csv", "zwick_kgf_semicolon.csv", "tester_kn_units_row.tsv",
                        "quoted_lbf_ms.csv"}) {
    const fs::path out = dir_ / (std::string(f) + ".json");
    const CliRun r = run("calibrate fit '" + (dir_ / f).string() +
                             "' --sensor index_tip --skip-cycles 3 --out '" + out.string() + "'",
                         dir_);
    ASSERT_EQ(r.code, 0) << f << ": " << r.err;
    const CalibrationSet set = read_calibration_json(out.string());
    ASSERT_EQ(set.sensors.size(), 1u);
    const SensorCalibration& c = set.sensors[0];
    EXPECT_EQ(c.sensor, "index_tip");
    // The same 2 % FS tolerance as the library test, at mid-range.
    const double mid = 0.5 * (c.adc_min + c.adc_max);
    EXPECT_NEAR(c.force_n(mid), generator_truth_force_n(truth, mid), 0.02 * truth.full_scale_n)
        << f << " model " << c.model;
    EXPECT_EQ(set.input_sha256.size(), 1u);
    EXPECT_EQ(set.input_sha256[0].size(), 64u);
  }
}

TEST_F(CalibrateCli, EvalJsonPrintsForceList) {
  const fs::path out = dir_ / "eval.json";
  ASSERT_EQ(run("calibrate fit '" + (dir_ / "instron_n_comma.csv").string() +
                    "' --sensor index_tip --model poly2 --out '" + out.string() + "'",
                dir_)
                .code,
            0);
  const CliRun r = run(
      "calibrate eval '" + out.string() + "' --sensor index_tip --adc 100 2000 3500 --json", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["force_n"].size(), 3u);
  const CalibrationSet set = read_calibration_json(out.string());
  ASSERT_NE(set.find("index_tip"), nullptr);
  const SensorCalibration& c = *set.find("index_tip");
  EXPECT_DOUBLE_EQ(j["force_n"][0].template get<double>(), c.force_n(100));
  EXPECT_DOUBLE_EQ(j["force_n"][2].template get<double>(), c.force_n(3500));
  EXPECT_EQ(j["model"], "poly2");
  const CliRun missing = run("calibrate eval '" + out.string() + "' --sensor thumb --adc 1", dir_);
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("no sensor 'thumb'"), std::string::npos) << missing.err;
}

TEST_F(CalibrateCli, TwoStreamRecoversOffset) {
  const fs::path out = dir_ / "pair.json";
  const CliRun r = run("calibrate fit --tester-log '" + (dir_ / "pair_tester.csv").string() +
                           "' --controller-log '" + (dir_ / "pair_controller.csv").string() +
                           "' --sensor index_tip --skip-cycles 3 --out '" + out.string() + "'",
                       dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const CalibrationSet set = read_calibration_json(out.string());
  std::ifstream tj(dir_ / "truth.json");
  const auto truth = nlohmann::json::parse(tj);
  ASSERT_TRUE(set.has_time_offset);
  // Within 3σ and half a 10 Hz sample of the generator's offset.
  EXPECT_NEAR(set.time_offset_s, truth["pair_offset_s"].get<double>(),
              3 * set.time_offset_sigma_s + 0.05);
  EXPECT_EQ(set.input_files.size(), 2u);
  EXPECT_EQ(set.sensors[0].sensor, "index_tip");
}

TEST_F(CalibrateCli, BadInputExitsTwoWithFileAndLine) {
  const fs::path bad = dir_ / "bad.csv";
  std::ofstream(bad) << "Time (s),Force (N),ADC\n0,1,2\n0.1,abc,3\n";
  const CliRun r =
      run("calibrate fit '" + bad.string() + "' --out '" + (dir_ / "x.json").string() + "'", dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(bad.string() + ":3: 'Force'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "x.json"));
}

TEST_F(CalibrateCli, ReportWritesPngAndMarkdownDeterministicJson) {
  const fs::path a = dir_ / "a.json", b = dir_ / "b.json", rep = dir_ / "report";
  const std::string log = "'" + (dir_ / "zwick_kgf_semicolon.csv").string() + "'";
  ASSERT_EQ(run("calibrate fit " + log + " --sensor ring_tip --skip-cycles 3 --loss huber --out '" +
                    a.string() + "' --report '" + rep.string() + "'",
                dir_)
                .code,
            0);
  ASSERT_EQ(run("calibrate fit " + log + " --sensor ring_tip --skip-cycles 3 --loss huber --out '" +
                    b.string() + "'",
                dir_)
                .code,
            0);
  std::ifstream fa(a), fb(b);
  std::stringstream sa, sb;
  sa << fa.rdbuf();
  sb << fb.rdbuf();
  EXPECT_EQ(sa.str(), sb.str());
  std::ifstream png(rep / "ring_tip.png", std::ios::binary);
  char sig[8] = {};
  png.read(sig, 8);
  EXPECT_EQ(std::string(sig, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  std::ifstream md(rep / "report.md");
  std::stringstream ms;
  ms << md.rdbuf();
  EXPECT_NE(ms.str().find("## Sensor `ring_tip`"), std::string::npos);
  EXPECT_NE(ms.str().find("ring_tip.png"), std::string::npos);
  for (const auto& e : fs::directory_iterator(rep))
    EXPECT_EQ(e.path().filename().string().rfind(".plot-", 0), std::string::npos);
}
