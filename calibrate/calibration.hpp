#pragma once
// A fitted FlexiForce calibration as the rest of foldhand consumes it (firmware tables, in-hand
// simulation). Written and read as the calibration JSON of `foldhand calibrate fit`.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace foldhand::calibrate {

// Quality figures of one sensor's fit.
struct FitMetrics {
  double rmse_n = 0;
  double mae_n = 0;
  double max_error_n = 0;
  double rmse_percent_fs = 0;
  double max_error_percent_fs = 0;
  double r_squared = 0;
  double hysteresis_percent_fs = 0;
  double repeatability_percent_fs = 0;
  double cv_rmse_n = 0;  // k-fold cross-validated RMSE
  double aic = 0;
  double bic = 0;
  int samples_used = 0;
  int samples_saturated = 0;
};

struct SensorCalibration {
  std::string sensor;  // name as in the hand file
  std::string model;   // "linear" | "power" | "poly2" | "poly3" | "hysteresis"
  std::vector<std::string> parameter_names;
  std::vector<double> parameters;
  Eigen::MatrixXd covariance;  // of `parameters`, scaled by the residual variance
  int adc_min = 0;             // valid ADC range (counts) covered by the data
  int adc_max = 0;
  int adc_saturation = 4095;   // at or above this code the reading is saturated
  int adc_bits = 12;
  double full_scale_n = 0;     // largest force of the calibration data
  FitMetrics metrics;

  // Force in N for an ADC code, from the fitted curve (for "hysteresis": the mean of the loading
  // and unloading branches). Defined for any code; callers clamp to [adc_min, adc_max].
  double force_n(double adc) const;
  // 95 % confidence half-width of force_n at `adc` (delta method on `covariance`).
  double force_band_n(double adc) const;
};

struct CalibrationSet {
  std::vector<SensorCalibration> sensors;
  std::string tool_version;
  std::vector<std::string> input_files;
  std::vector<std::string> input_sha256;
  std::string options;  // the command line options, as text, for provenance

  const SensorCalibration* find(const std::string& sensor) const;
};

// Reads a calibration JSON; throws foldhand::InputError naming the file and key on bad input.
CalibrationSet read_calibration_json(const std::string& path);
// Parses calibration JSON text (`source` names it in errors).
CalibrationSet parse_calibration_json(const std::string& text, const std::string& source);
// Serialises deterministically (same set → same bytes).
std::string calibration_to_json(const CalibrationSet& set);

}  // namespace foldhand::calibrate
