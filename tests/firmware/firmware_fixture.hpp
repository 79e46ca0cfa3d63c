#pragma once
// Shared helpers of the firmware header tests: inputs built in memory, a scratch directory, and
// running the external compilers / qemu through std::system.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "calibrate/calibration.hpp"
#include "calibrate/models.hpp"
#include "firmware_params/header_generator.hpp"
#include "model/hand/default_hand.hpp"
#include "model/palm/palm_table.hpp"

namespace foldhand::firmware::testing {

inline const std::string kExampleDir =
    std::string(FOLDHAND_SOURCE_DIR) + "/firmware_params/example";
inline const std::string kStrict = "-Wall -Wextra -Werror -pedantic";
inline const std::string kArmCc = "arm-none-eabi-gcc -mcpu=cortex-m3 -mthumb -std=c99 " + kStrict;

inline std::string scratch_dir(const std::string& tag) {
  std::string tmpl =
      (std::filesystem::temp_directory_path() / ("foldhand-fw-" + tag + "-XXXXXX")).string();
  if (!::mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
  return tmpl;
}

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `cmd` through the shell with stdout and stderr captured into `log`; returns the exit code.
inline int run(const std::string& cmd, std::string* log = nullptr) {
  const std::string log_path = std::filesystem::temp_directory_path() /
                               ("foldhand-fw-log-" + std::to_string(::getpid()) + ".txt");
  const int rc = std::system(("(" + cmd + ") > '" + log_path + "' 2>&1").c_str());
  if (log) *log = read_text(log_path);
  std::filesystem::remove(log_path);
  if (rc == -1) return -1;
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + WTERMSIG(rc);
}

// One calibration per hand sensor, a different curve model each, with parameters in conductance
// units (µS; models.hpp): plausible FlexiForce A101 curves reaching ≈ 35–50 N at the top of the
// valid range. The front end is the hand's.
inline calibrate::SensorCalibration sensor_calibration(const model::Sensor& s,
                                                       calibrate::ModelKind kind,
                                                       std::vector<double> p) {
  calibrate::SensorCalibration c;
  c.sensor = s.name;
  c.model = calibrate::model_name(kind);
  c.parameter_names = calibrate::parameter_names(kind);
  c.parameters = std::move(p);
  c.covariance = Eigen::MatrixXd::Zero(c.parameters.size(), c.parameters.size());
  c.standard_errors.assign(c.parameters.size(), 0.0);
  c.adc_min = 20;
  c.adc_max = 4000;
  c.adc_saturation = 4095;
  c.adc_bits = s.front_end.adc_bits;
  c.v_ref_v = s.front_end.v_ref_v;
  c.feedback_resistance_ohm = s.front_end.feedback_resistance_ohm;
  c.adc_reference_v = s.front_end.adc_reference_v;
  c.full_scale_n = c.force_n(c.adc_max);
  c.metrics.samples_used = 200;
  return c;
}

inline calibrate::CalibrationSet make_calibration(const model::Hand& hand) {
  using calibrate::ModelKind;
  const std::vector<std::pair<ModelKind, std::vector<double>>> curves = {
      {ModelKind::kLinear, {0.135, -0.05}},
      {ModelKind::kPower, {0.08, 1.1}},
      {ModelKind::kPoly2, {-0.2, 0.10, 8e-5}},
      {ModelKind::kPoly3, {0.1, 0.09, 1e-4, -1e-7}},
      {ModelKind::kHysteresis, {0.0, 0.12, 6e-5, 0.13, 4e-5}}};
  calibrate::CalibrationSet set;
  set.tool_version = "test";
  set.options = "in-memory test calibration";
  for (size_t i = 0; i < hand.sensors.size(); ++i) {
    const auto& [kind, p] = curves[i % curves.size()];
    set.sensors.push_back(sensor_calibration(hand.sensors[i], kind, p));
  }
  return set;
}

inline FirmwareInputs make_inputs(const model::Hand& hand, bool with_palm = true,
                                  int palm_rows = HeaderOptions{}.palm_rows) {
  FirmwareInputs in;
  in.hand = hand;
  in.hand_source = "<test hand>";
  in.calibration = make_calibration(hand);
  in.calibration_source = "test-calibration.json";
  if (with_palm)
    in.palm = model::palm_fold_table(hand, palm_rows);
  else
    in.palm_note = "left out by the test";
  return in;
}

// Compiles `main_c` (and `extra` sources) against a header text in a fresh directory; returns
// the compiler's exit code, its output in `log`.
inline int compile_against(const std::string& header, const std::string& compiler,
                           const std::string& main_c, std::string* log,
                           const std::string& tag = "cc") {
  const std::string dir = scratch_dir(tag);
  write_text(dir + "/hand_params.h", header);
  write_text(dir + "/main.c", main_c);
  const int rc = run("cd '" + dir + "' && " + compiler + " -I. -c main.c -o main.o", log);
  std::filesystem::remove_all(dir);
  return rc;
}

}  // namespace foldhand::firmware::testing
