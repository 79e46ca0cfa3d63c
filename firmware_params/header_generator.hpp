#pragma once
// Generates the STM32F103 parameter header (hand_params.h) from a hand design and a sensor
// calibration: integer and Q16.16 values only, the controller has no FPU. Layout and fixed-point
// formats: firmware_params/README.md.
#include <optional>
#include <string>
#include <vector>

#include "calibrate/calibration.hpp"
#include "firmware_params/force_table.hpp"
#include "model/hand/hand.hpp"
#include "model/palm/palm_table.hpp"

namespace foldhand::firmware {

// Bumped whenever a name, a unit or a format of the header changes; the firmware can refuse a
// header it was not written for.
// 2: identifiers without the repeated kind (HAND_SERVO_THUMB_…), _RATED_FULL_SCALE_MN and
// _CALIBRATED_MAX_MN instead of _FULL_SCALE_MN, force tables clamped at 0 mN.
inline constexpr int kHeaderSchemaVersion = 2;

struct HeaderOptions {
  int table_points = 33;                    // ADC→force nodes per sensor: 17 or 33
  int palm_rows = 11;                       // palm fold table rows (10 steps, Sec. III.C)
  double max_table_error_percent_fs = 0.5;  // refuse a table less accurate than this
};

struct FirmwareInputs {
  model::Hand hand;
  std::string hand_source;  // file name (or "<default hand>"), for the banner and errors
  calibrate::CalibrationSet calibration;
  std::string calibration_source;
  // The palm fold table (model::palm_fold_table(hand, options.palm_rows)); absent → the header
  // says so and carries no palm section.
  std::optional<model::PalmTable> palm;
  std::string palm_note;  // why the palm table is absent (printed in the header)
};

struct GeneratedHeader {
  std::string text;         // the header, byte for byte
  std::string source_hash;  // HAND_PARAMS_SOURCE_HASH (sha256 hex of the canonical inputs)
  std::string canonical_inputs;
  std::vector<std::string> sensor_names;  // hand order
  std::vector<ForceTable> force_tables;   // hand sensor order
  bool has_palm = false;
  // Summary for `--json`.
  std::string summary_json(const std::string& out_path) const;
};

// Validates everything the header depends on and renders it. Throws foldhand::InputError naming
// the input (hand or calibration source), the key and what was expected; nothing is returned on
// error, so a caller that writes only on success never leaves a partial file.
GeneratedHeader generate_hand_params_header(const FirmwareInputs& in, const HeaderOptions& opt);

// Canonical text whose sha256 is HAND_PARAMS_SOURCE_HASH: schema, options, canonical hand YAML,
// canonical calibration JSON.
std::string canonical_firmware_inputs(const FirmwareInputs& in, const HeaderOptions& opt);

// Q16.16 of `value`; throws InputError(source, key) when it does not fit int32.
int32_t to_q16(double value, const std::string& source, const std::string& key);

}  // namespace foldhand::firmware
