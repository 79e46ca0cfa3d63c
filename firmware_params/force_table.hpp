#pragma once
// ADC-counts → force lookup table for one fingertip sensor, as the firmware evaluates it: nodes
// uniformly spaced in counts from the bottom of the valid range, so a conversion is one subtract,
// one shift, one multiply and one shift (no division, no floating point; the STM32F103 has no FPU).
#include <cstdint>
#include <string>
#include <vector>

#include "calibrate/calibration.hpp"

namespace foldhand::firmware {

struct ForceTable {
  int points = 0;   // 17 or 33 nodes
  int shift = 0;    // node spacing is 2^shift counts
  int adc_min = 0;  // valid range [adc_min, adc_max]; codes outside are clamped to it
  int adc_max = 0;
  int adc_saturation = 0;  // codes ≥ this (or above the ADC's full code) return the saturated code
  int adc_bits = 12;
  std::vector<int32_t> values_mn;  // force at adc_min + i·2^shift, mN
  bool least_squares = false;      // node values from the least-squares fit (else: sampled curve)
  // Conversion error of the integer table against the double-precision curve over every code of
  // the valid range (clamped codes compare against the clamped curve).
  // Forces are never negative: where the fitted curve is below 0 N at the calibration's lowest
  // code (its intercept: amplifier offset, preload — typically −44…−148 mN), adc_min is raised to
  // the first code with a non-negative force and lower codes are clamped to it. The error below
  // is measured over the calibration's whole valid range against max(0, curve).
  bool clamped_below_zero = false;
  double curve_at_adc_min_n = 0;  // the fitted curve at the calibration's adc_min
  int zero_until_code = 0;        // the raised adc_min (when clamped_below_zero)
  double max_error_n = 0;
  double max_error_percent_fs = 0;
  int worst_code = 0;
  bool operator==(const ForceTable&) const = default;
};

// Builds the table for `points` ∈ {17, 33}. Throws InputError (file `source`, key
// `sensors[<name>]...`) for an empty valid range, a curve that is not finite or not monotone
// non-decreasing on the valid range, values that overflow int32 mN, or a cell step whose
// interpolation product overflows 32 bits.
ForceTable build_force_table(const calibrate::SensorCalibration& cal, int points,
                             const std::string& source);

// The conversion exactly as the generated C code performs it, for a code of the valid range
// (no saturation handling): used to measure the table error.
int32_t interpolate_force_table(const ForceTable& t, int adc);

}  // namespace foldhand::firmware
