#pragma once
// Does a calibration cover a hand? One function answers it for `foldhand calibrate check` and
// `foldhand firmware` (which refuses what this refuses), so both give the same reasons.
//
// Per sensor of the hand: covered, missing (no calibration of that name), fitted on another front
// end (ADC bits, V_ref, R_F or ADC reference differ from the hand's sensor), and — only when a
// maximum age is given — stale (dated more than max_age_days before today) or undated (age
// unknown). Calibrated sensors the hand does not have are listed as extra (never an error).
#include <string>
#include <vector>

#include "calibrate/calibration.hpp"
#include "model/hand/hand.hpp"

namespace foldhand::calibrate {

enum class CoverageStatus { kCovered, kMissing, kFrontEnd, kStale, kUndated };
const char* coverage_status_name(CoverageStatus s);  // "covered", "missing", "front_end", …

struct SensorCoverage {
  std::string sensor;  // the hand's sensor name
  CoverageStatus status = CoverageStatus::kCovered;
  std::string key;     // calibration key the reason is about ("sensors", "sensors[x].front_end")
  std::string reason;  // what is wrong and what was expected; "" when covered
  std::string date;    // the calibration's date ("" = undated or missing)
  long age_days = -1;  // today − date, −1 when unknown
};

struct CoverageOptions {
  int max_age_days = -1;  // < 0: age is reported, not checked
  long today_days = 0;    // today as days since 1970-01-01 (dates.hpp)
};

struct CoverageReport {
  std::vector<SensorCoverage> sensors;  // hand order
  std::vector<std::string> extra;       // calibrated, not in the hand (the firmware ignores them)
  bool accepted() const;                // every sensor covered
  // One line per refused sensor: "'ring_tip': no calibration for sensor 'ring_tip' …".
  std::string refusal() const;
  std::string text(const std::string& calib_source) const;  // the table `calibrate check` prints
  std::string json() const;
};

// `hand_source` names the hand in reasons ("sensors[3] in hand.yaml").
CoverageReport check_coverage(const model::Hand& hand, const std::string& hand_source,
                              const CalibrationSet& set, const CoverageOptions& opt);

// Throws InputError(calib_source, key of the first refused sensor, every reason) unless accepted.
void require_coverage(const CoverageReport& report, const std::string& calib_source);

}  // namespace foldhand::calibrate
