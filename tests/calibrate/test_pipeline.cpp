// Pipeline-level input errors (each names the file and the option or column) and the multi-file /
// multi-column sensor rules.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "calibrate/generator.hpp"
#include "calibrate/pipeline.hpp"
#include "model/hand/default_hand.hpp"
#include "model/io/input_error.hpp"

namespace fs = std::filesystem;
using namespace foldhand;
using namespace foldhand::calibrate;

namespace {

fs::path temp_dir() {
  const fs::path d =
      fs::temp_directory_path() / ("foldhand_calib_pipe_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::string write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p.string();
}

void expect_error(const FitRequest& req, const std::string& key, const std::string& what) {
  try {
    run_calibration(req, model::default_hand());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

std::string generated_log(const fs::path& dir) {
  GeneratorOptions g;
  g.sample_rate_hz = 10;
  return write(dir / "ok.csv", format_single_log(generate_record(g), LogFormat{}));
}

}  // namespace

TEST(PipelineErrors, NoInput) {
  expect_error({}, "logs", "no input");
}

TEST(PipelineErrors, TwoStreamNeedsBoth) {
  FitRequest r;
  r.tester_log = "t.csv";
  expect_error(r, "controller_log", "need both");
}

TEST(PipelineErrors, SeveralAdcColumnsNeedSensor) {
  const fs::path d = temp_dir();
  FitRequest r;
  r.logs = {write(d / "two.csv", "Force (N),thumb_tip,index_tip\n1,2,3\n2,3,4\n")};
  expect_error(r, "adc", "several ADC columns");
  r.sensor = "ring_tip";
  expect_error(r, "ring_tip", "no ADC column of that name");
}

TEST(PipelineErrors, TooFewUsableSamples) {
  const fs::path d = temp_dir();
  FitRequest r;
  r.logs = {write(d / "short.csv", "Force (N),ADC\n1,20\n2,40\n3,60\n")};
  expect_error(r, "ADC", "usable samples");
}

TEST(PipelineErrors, ControllerColumnMissingAndConstant) {
  const fs::path d = temp_dir();
  FitRequest r;
  r.tester_log = generated_log(d);
  std::string ctrl = "Time (s),thumb_tip\n";
  for (int i = 0; i < 100; ++i) ctrl += std::to_string(i * 0.1) + ",7\n";
  r.controller_log = write(d / "ctrl.csv", ctrl);
  // The only ADC column carries another hand sensor's name: a likely mix-up, refused.
  r.sensor = "index_tip";
  expect_error(r, "index_tip", "is another sensor of the hand");
  r.sensor = "thumb_tip";
  expect_error(r, "time", "constant");
  // With several columns, a name that none holds is refused.
  std::string two = "Time (s),thumb_tip,ring_tip\n";
  for (int i = 0; i < 100; ++i) two += std::to_string(i * 0.1) + ",7,8\n";
  r.controller_log = write(d / "ctrl2.csv", two);
  r.sensor = "index_tip";
  expect_error(r, "index_tip", "no ADC column of that name");
}

TEST(Pipeline, FilesOfOneSensorAreConcatenated) {
  const fs::path d = temp_dir();
  GeneratorOptions g;
  g.sample_rate_hz = 10;
  g.seed = 2;
  const std::string a = generated_log(d);
  const std::string b = write(d / "b.csv", format_single_log(generate_record(g), LogFormat{}));
  FitRequest r;
  r.logs = {a, b};
  r.sensor = "middle_tip";
  r.preprocess.skip_cycles = 3;
  r.fit.model = "linear";
  const CalibrationRun run = run_calibration(r, model::default_hand());
  ASSERT_EQ(run.set.sensors.size(), 1u);
  EXPECT_EQ(run.series[0].sources.size(), 2u);
  // Two records of 11 cycles each; the first 3 (conditioning of the first file) are skipped.
  EXPECT_EQ(run.series[0].cycles, 22);
  EXPECT_EQ(run.set.input_sha256.size(), 2u);
}
