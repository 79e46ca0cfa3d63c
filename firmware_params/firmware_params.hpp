#pragma once
// Everything hand_params.h carries, as values: computed from a hand and a sensor calibration by
// compute_firmware_params (firmware_params.cpp: the validation and every SI → integer conversion),
// written as C text by emit_hand_params_header (header_emitter.cpp: formatting only). Units are
// those of the header (mN, µm, µs, mdeg, ADC counts, Q16.16 = value · 2^16 in int32); the member
// names carry them as the header's macros do. Layout of the header: firmware_params/README.md.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "firmware_params/force_table.hpp"
#include "firmware_params/header_generator.hpp"

namespace foldhand::firmware {

// PD error clamp (mN): keeps the Q16 products of hand_thumb_pd_step inside int64.
inline constexpr int32_t kThumbErrorLimitMn = 1 << 24;

// What the banner and the provenance macros say.
struct Provenance {
  std::string hand_name;
  std::string hand_source;         // file name or "<default hand>": banner only, not hashed
  std::string calibration_source;  // likewise
  std::string calibration_tool_version;
  std::string generator_version;  // foldhand's version (kVersion)
  int table_points = 0;
  int palm_rows = 0;
  std::string canonical_inputs;  // canonical_firmware_inputs(): schema, options, hand, calibration
  std::string source_hash;       // sha256 hex of canonical_inputs
  bool operator==(const Provenance&) const = default;
};

struct SensorLog {
  std::string file, sha256;
  bool operator==(const SensorLog&) const = default;
};

// One fingertip sensor: its ADC → force table and what the comment above it reports.
struct SensorParams {
  std::string name, id;  // hand-file name, C identifier (HAND_SENSOR_<id>)
  std::string finger, model;
  ForceTable table;
  int32_t rated_full_scale_mn = 0;  // the sensor's rating (hand file full_scale_n)
  int32_t calibrated_max_mn = 0;    // largest force of the calibration data
  int64_t table_max_error_un = 0;   // the table's error, rounded up to whole µN
  int64_t cell_limit_mn = 0;        // largest cell step the 32-bit interpolation product allows
  // Provenance of the calibration, for the comment.
  std::string calibration_model, date, fit_tool_version;
  double rmse_mn = 0, rmse_percent_fs = 0;
  int64_t samples_used = 0;
  int calibration_adc_min = 0;  // the calibration's own lowest code (before a raise to F ≥ 0)
  double curve_at_adc_min_mn = 0;
  std::vector<SensorLog> logs;
  bool operator==(const SensorParams&) const = default;
};

struct ServoParams {
  std::string name, id, model;
  int32_t channel = 0;
  int32_t pulse_min_us = 0, pulse_neutral_us = 0, pulse_max_us = 0, period_us = 0;
  int32_t direction = 1;  // +1: a longer pulse winds the tendon
  int32_t travel_mdeg = 0;
  int32_t mdeg_per_us_q16 = 0;  // winding angle per µs of pulse
  int32_t us_per_deg_q16 = 0;   // µs per whole degree (keeps ~6 significant digits)
  bool operator==(const ServoParams&) const = default;
};

struct FingerParams {
  std::string name, id;
  int servo = 0;    // index into FirmwareParams::servos
  int sensor = -1;  // index into FirmwareParams::sensors, −1 for none
  int32_t tendon_pulley_radius_um = 0;
  int32_t tendon_stroke_um = 0;  // the servo's whole travel wound on the pulley
  int32_t tendon_um_per_us_q16 = 0;
  int32_t us_per_tendon_um_q16 = 0;
  bool operator==(const FingerParams&) const = default;
};

// The thumb's PD force loop (Sec. III.C); deg/N and mdeg/mN are the same number.
struct ThumbControl {
  int finger = 0, servo = 0, sensor = 0;  // indices into fingers, servos, sensors
  int32_t force_setpoint_mn = 0;
  int32_t kp_mdeg_per_mn_q16 = 0;
  int32_t kd_mdeg_s_per_mn_q16 = 0;
  int32_t kd_per_step_mdeg_per_mn_q16 = 0;  // KD / loop period: the gain a step applies
  int32_t loop_period_us = 0;
  int32_t output_clamp_mdeg = 0;
  int32_t error_limit_mn = kThumbErrorLimitMn;
  bool operator==(const ThumbControl&) const = default;
};

struct SafetyLimits {
  int32_t max_fingertip_force_mn = 0;
  int32_t max_tendon_tension_mn = 0;
  bool operator==(const SafetyLimits&) const = default;
};

// The palm's quasi-static fold table at the palm servo's whole-µs pulses; row 0 fully wound.
struct PalmFoldTable {
  int servo = 0;  // index into FirmwareParams::servos
  std::vector<std::string> frame_names, frame_ids;
  std::vector<int32_t> pulse_us, release_um;
  std::vector<int32_t> angle_mdeg;  // row-major, rows × frames
  size_t rows() const { return pulse_us.size(); }
  int32_t angle(size_t row, size_t frame) const {
    return angle_mdeg[row * frame_ids.size() + frame];
  }
  bool operator==(const PalmFoldTable&) const = default;
};

struct FirmwareParams {
  Provenance provenance;
  std::vector<SensorParams> sensors;  // hand order
  std::vector<ServoParams> servos;
  std::vector<FingerParams> fingers;
  std::optional<ThumbControl> thumb;  // absent: the hand has no finger named thumb
  SafetyLimits safety;
  bool palm_folds = true;             // false: a fixed palm (no palm servo)
  std::optional<PalmFoldTable> palm;  // absent: fixed palm, --no-palm, or no table given
  std::string palm_absent_reason;     // why, when absent
  bool operator==(const FirmwareParams&) const = default;
};

// Validates the inputs and computes every value of the header. Pure: no I/O, the same inputs give
// an equal value. Throws foldhand::InputError naming the input (hand or calibration source), the
// key and what was expected.
FirmwareParams compute_firmware_params(const FirmwareInputs& in, const HeaderOptions& opt);

// The header text of `p`, byte for byte; formatting only, no model arithmetic.
std::string emit_hand_params_header(const FirmwareParams& p);

}  // namespace foldhand::firmware
