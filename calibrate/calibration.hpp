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
  int adc_saturation = 4095;  // at or above this code the reading is saturated
  int adc_bits = 12;
  double full_scale_n = 0;  // largest force of the calibration data
  FitMetrics metrics;

  // Added: the front end the fit was made for (model/hand/hand.hpp SensorFrontEnd); defaults are
  // those of default_hand(). The curve is a function of conductance G = 1/R_S in µS, obtained from
  // the code as G = code·adc_reference_v/((2^adc_bits − 1)·|v_ref_v|·feedback_resistance_ohm).
  double v_ref_v = -1.0;
  double feedback_resistance_ohm = 10e3;
  double adc_reference_v = 3.3;
  // Robust loss used for this sensor and its scale in N (0 for "none").
  std::string loss = "none";
  double loss_scale_n = 0;
  // Standard errors of `parameters` (square roots of the covariance diagonal).
  std::vector<double> standard_errors;

  // Provenance of this sensor's fit, kept through `calibrate merge` (schema 2; a schema-1 file's
  // sensors get the file's top-level tool version, options and inputs, and no date): the day the
  // logs were recorded (YYYY-MM-DD, `fit --date`; "" = undated), the tool and options of the fit,
  // the log files it was fitted from with their SHA-256, and for two-stream logs the clock offset.
  std::string date;
  std::string fit_tool_version;
  std::string fit_options;
  std::vector<std::string> input_files;
  std::vector<std::string> input_sha256;
  bool has_time_offset = false;
  double time_offset_s = 0;
  double time_offset_sigma_s = 0;

  // Conductance in µS for an ADC code (see above).
  double conductance_us(double adc) const;
  // Force on one branch (+1 loading, −1 unloading, 0 mean); equals force_n for models without
  // hysteresis.
  double force_branch_n(double adc, int branch) const;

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

  // Added provenance of the fit: random seed (cross-validation folds), folds and how they were
  // formed ("cycle" or "shuffle"), robust loss and its scale.
  unsigned long long seed = 0;
  int cv_folds = 5;
  std::string cv_fold_method = "cycle";
  std::string loss = "none";  // "none" | "huber" | "cauchy"
  double loss_scale_n = 0;    // scale of the robust loss (N); 0 for "none"
  // False for a merged file: its sensors come from several fits, each with its own provenance,
  // so there is no run-level `fit` block.
  bool has_fit = true;
  // Two-stream logs: controller clock − tester clock, by cross-correlation; sigma from block
  // bootstrap. has_time_offset is false for single-file logs (and for runs with several pairs:
  // then each sensor carries its own).
  bool has_time_offset = false;
  double time_offset_s = 0;
  double time_offset_sigma_s = 0;

  const SensorCalibration* find(const std::string& sensor) const;
};

// The schema this build writes ("foldhand.calibration/2"); "foldhand.calibration/1" is still read.
inline constexpr const char* kCalibrationSchema = "foldhand.calibration/2";

// Reads a calibration JSON; throws foldhand::InputError naming the file and key on bad input.
CalibrationSet read_calibration_json(const std::string& path);
// Parses calibration JSON text (`source` names it in errors).
CalibrationSet parse_calibration_json(const std::string& text, const std::string& source);
// Serialises deterministically (same set → same bytes).
std::string calibration_to_json(const CalibrationSet& set);

}  // namespace foldhand::calibrate
