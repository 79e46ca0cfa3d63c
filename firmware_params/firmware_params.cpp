// compute_firmware_params: the edge between the SI model and the firmware's integer units. Every
// value of hand_params.h is validated and converted here; the emitter only formats the result.
#include "firmware_params/firmware_params.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>

#include "calibrate/coverage.hpp"
#include "firmware_params/c_identifier.hpp"
#include "model/grasp/grasp_configuration.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/io/input_error.hpp"
#include "model/io/sha256.hpp"
#include "model/io/version.hpp"
#include "model/palm/palm_folds.hpp"
#include "model/palm/servo_map.hpp"

namespace foldhand::firmware {

namespace {

// rad → mdeg in one division, as the header has always been computed (1000 · kRadToDeg of
// model/util/angle.hpp can differ in the last bit, and the header is compared byte for byte).
constexpr double kRadToMdeg = 180000.0 / std::numbers::pi;

// Round a finite value to int32, or throw naming the key.
int32_t to_int32(double v, const std::string& source, const std::string& key,
                 const std::string& what) {
  const double r = std::round(v);
  if (!std::isfinite(r) || r > std::numeric_limits<int32_t>::max() ||
      r < -double(std::numeric_limits<int32_t>::max()))
    throw InputError(source, 0, key,
                     what + " does not fit a 32-bit integer (value " + std::to_string(v) + ")");
  return static_cast<int32_t>(r);
}

// The word a name of this kind would repeat after its HAND_<KIND>_ prefix.
std::string kind_word(const std::string& kind) {
  if (kind == "sensors") return "SENSOR";
  if (kind == "servos") return "SERVO";
  if (kind == "fingers") return "FINGER";
  if (kind == "palm.frames") return "FRAME";
  return "";
}

// Assigns identifiers to names of one kind, without the repeated kind word (`thumb_servo` →
// HAND_SERVO_THUMB), refusing empty and colliding ones (`thumb` and `thumb_servo` collide).
std::vector<std::string> identifiers(const std::vector<std::string>& names, const std::string& kind,
                                     const std::string& source) {
  std::vector<std::string> ids;
  std::map<std::string, size_t> seen;
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string key = kind + "[" + std::to_string(i) + "].name";
    std::string id = c_identifier_without_kind(names[i], kind_word(kind));
    if (id.empty())
      throw InputError(source, 0, key,
                       "name '" + comment_safe(names[i]) +
                           "' has no letter or digit to build a C identifier from");
    auto [it, fresh] = seen.emplace(id, i);
    if (!fresh)
      throw InputError(source, 0, key,
                       "name '" + comment_safe(names[i]) + "' maps to the C identifier " + id +
                           ", as does " + kind + "[" + std::to_string(it->second) + "] ('" +
                           comment_safe(names[it->second]) + "'); rename one of them");
    ids.push_back(id);
  }
  return ids;
}

template <typename V, typename F>
std::vector<std::string> names_of(const V& items, F name) {
  std::vector<std::string> out;
  for (const auto& x : items) out.push_back(name(x));
  return out;
}

void check_options(const HeaderOptions& opt) {
  if (opt.table_points != 17 && opt.table_points != 33)
    throw InputError("", 0, "table_points",
                     "expected 17 or 33, got " + std::to_string(opt.table_points));
  if (opt.palm_rows < 2 || opt.palm_rows > 256)
    throw InputError("", 0, "palm_rows", "expected 2…256 rows");
}

void check_counts(const model::Hand& hand, const std::string& hsrc) {
  if (hand.sensors.empty() || hand.sensors.size() > 255)
    throw InputError(hsrc, 0, "sensors", "expected 1…255 sensors");
  if (hand.servos.empty() || hand.servos.size() > 255)
    throw InputError(hsrc, 0, "servos", "expected 1…255 servos");
  if (hand.fingers.empty() || hand.fingers.size() > 255)
    throw InputError(hsrc, 0, "fingers", "expected 1…255 fingers (the thumb first)");
}

// Largest cell step (mN) whose interpolation product step · f, f < 2^shift, fits 32 bits.
int64_t cell_limit_mn(int shift) {
  return shift == 0 ? 2147483647LL
                    : std::min<int64_t>(2147483647LL, 4294967295LL / ((1LL << shift) - 1));
}

SensorParams sensor_params(const model::Sensor& s, const std::string& id,
                           const calibrate::SensorCalibration& cal, const FirmwareInputs& in,
                           const HeaderOptions& opt) {
  const std::string& csrc = in.calibration_source;
  const std::string key = "sensors[" + s.name + "]";
  SensorParams p;
  p.name = s.name;
  p.id = id;
  p.finger = s.finger;
  p.model = s.model;
  p.table = build_force_table(cal, opt.table_points, csrc);
  const ForceTable& t = p.table;
  if (t.max_error_percent_fs > opt.max_table_error_percent_fs)
    throw InputError(csrc, 0, key + ".parameters",
                     "a " + std::to_string(opt.table_points) +
                         "-point table reproduces the "
                         "curve only to " +
                         std::to_string(t.max_error_percent_fs) + " % FS (at code " +
                         std::to_string(t.worst_code) + "); expected at most " +
                         std::to_string(opt.max_table_error_percent_fs) + " % FS");
  p.rated_full_scale_mn =
      to_int32(s.full_scale_n * 1e3, in.hand_source, key + ".full_scale_n", "rated full scale");
  p.calibrated_max_mn =
      to_int32(cal.full_scale_n * 1e3, csrc, key + ".full_scale_n", "calibrated range");
  p.table_max_error_un = static_cast<int64_t>(std::ceil(t.max_error_n * 1e6));
  p.cell_limit_mn = cell_limit_mn(t.shift);
  p.calibration_model = cal.model;
  p.date = cal.date;
  p.fit_tool_version = cal.fit_tool_version;
  p.rmse_mn = cal.metrics.rmse_n * 1e3;
  p.rmse_percent_fs = cal.metrics.rmse_percent_fs;
  p.samples_used = cal.metrics.samples_used;
  p.calibration_adc_min = cal.adc_min;
  p.curve_at_adc_min_mn = t.curve_at_adc_min_n * 1e3;
  for (size_t k = 0; k < cal.input_files.size(); ++k)
    p.logs.push_back({cal.input_files[k], k < cal.input_sha256.size() ? cal.input_sha256[k] : ""});
  return p;
}

std::vector<SensorParams> sensors_params(const FirmwareInputs& in, const HeaderOptions& opt,
                                         const std::vector<std::string>& ids) {
  const model::Hand& hand = in.hand;
  // Covered, on the hand's front end: the one check `calibrate check` runs too.
  calibrate::require_coverage(calibrate::check_coverage(hand, in.hand_source, in.calibration, {}),
                              in.calibration_source);
  std::vector<SensorParams> out;
  for (size_t i = 0; i < hand.sensors.size(); ++i)
    out.push_back(sensor_params(hand.sensors[i], ids[i], *in.calibration.find(hand.sensors[i].name),
                                in, opt));
  return out;
}

ServoParams servo_params(const model::Servo& s, size_t i, const std::string& id,
                         const std::string& hsrc) {
  const std::string k = "servos[" + std::to_string(i) + "].";
  ServoParams o;
  o.name = s.name;
  o.id = id;
  o.model = s.model;
  if (s.channel < 0 || s.channel > 255)
    throw InputError(hsrc, 0, k + "channel", "expected a channel 0…255");
  o.channel = s.channel;
  if (!(s.period_us >= 1 && s.period_us <= 65535))
    throw InputError(hsrc, 0, k + "period_us",
                     "expected a PWM period of 1…65535 µs (16-bit timer at 1 µs per tick), got " +
                         std::to_string(s.period_us));
  o.period_us = to_int32(s.period_us, hsrc, k + "period_us", "period");
  auto pulse = [&](double v, const char* name) {
    if (!(v > 0 && v <= s.period_us))
      throw InputError(hsrc, 0, k + name,
                       "pulse " + std::to_string(v) + " µs is outside the timer period (0, " +
                           std::to_string(s.period_us) + "] µs");
    return to_int32(v, hsrc, k + name, "pulse");
  };
  o.pulse_min_us = pulse(s.pulse_min_us, "pulse_min_us");
  o.pulse_neutral_us = pulse(s.pulse_neutral_us, "pulse_neutral_us");
  o.pulse_max_us = pulse(s.pulse_max_us, "pulse_max_us");
  if (!(o.pulse_min_us < o.pulse_neutral_us && o.pulse_neutral_us < o.pulse_max_us))
    throw InputError(hsrc, 0, k + "pulse_neutral_us",
                     "expected pulse_min_us < pulse_neutral_us < pulse_max_us (whole µs), got " +
                         std::to_string(o.pulse_min_us) + ", " +
                         std::to_string(o.pulse_neutral_us) + ", " +
                         std::to_string(o.pulse_max_us));
  if (s.direction != 1 && s.direction != -1)
    throw InputError(hsrc, 0, k + "direction", "expected +1 or -1");
  o.direction = s.direction;
  if (!(s.travel_rad > 0 && s.travel_rad <= 4 * std::numbers::pi))
    throw InputError(hsrc, 0, k + "travel_deg", "expected a travel in (0, 720] degrees");
  o.travel_mdeg = to_int32(s.travel_rad * kRadToMdeg, hsrc, k + "travel_deg", "travel");
  const double span = o.pulse_max_us - o.pulse_min_us;
  o.mdeg_per_us_q16 = to_q16(s.travel_rad * kRadToMdeg / span, hsrc, k + "travel_deg");
  // µs per whole degree keeps ~6 significant digits (µs per mdeg would keep ~3).
  o.us_per_deg_q16 = to_q16(span / (s.travel_rad * kRadToMdeg / 1000.0), hsrc, k + "travel_deg");
  return o;
}

FingerParams finger_params(const model::Hand& hand, size_t i, const std::string& id,
                           const std::vector<ServoParams>& servos, const std::string& hsrc) {
  const auto& f = hand.fingers[i];
  const std::string k = "fingers[" + std::to_string(i) + "].";
  FingerParams o;
  o.name = f.name;
  o.id = id;
  o.servo = hand.servo_index(f.servo);
  if (o.servo < 0)
    throw InputError(hsrc, 0, k + "servo", "no servo named '" + comment_safe(f.servo) + "'");
  o.sensor = f.sensor.empty() ? -1 : hand.sensor_index(f.sensor);
  if (!f.sensor.empty() && o.sensor < 0)
    throw InputError(hsrc, 0, k + "sensor", "no sensor named '" + comment_safe(f.sensor) + "'");
  if (!(f.tendon_pulley_radius_m > 0 && f.tendon_pulley_radius_m < 1))
    throw InputError(hsrc, 0, k + "tendon_pulley_radius_mm", "expected a positive radius");
  const ServoParams& so = servos[o.servo];
  // The whole travel wound on the finger's pulley (model/palm/servo_map.hpp).
  const double stroke_um =
      model::pulley_tendon_m(hand.servos[o.servo].travel_rad, f.tendon_pulley_radius_m) * 1e6;
  const std::string rkey = k + "tendon_pulley_radius_mm";
  o.tendon_pulley_radius_um = to_int32(f.tendon_pulley_radius_m * 1e6, hsrc, rkey, "pulley radius");
  o.tendon_stroke_um = to_int32(stroke_um, hsrc, rkey, "tendon stroke");
  const double span = so.pulse_max_us - so.pulse_min_us;
  o.tendon_um_per_us_q16 = to_q16(stroke_um / span, hsrc, rkey);
  o.us_per_tendon_um_q16 = to_q16(span / stroke_um, hsrc, rkey);
  return o;
}

// The control section's checks and conversions, whether or not the hand has a thumb (the safety
// limits are always emitted and the loop values always validated).
ThumbControl control_values(const model::Control& c, const std::string& hsrc) {
  if (!(c.loop_period_s > 0 && c.loop_period_s <= 1))
    throw InputError(hsrc, 0, "control.loop_period_ms", "expected a loop period in (0, 1000] ms");
  ThumbControl t;
  t.loop_period_us = to_int32(c.loop_period_s * 1e6, hsrc, "control.loop_period_ms", "period");
  if (t.loop_period_us < 1)
    throw InputError(hsrc, 0, "control.loop_period_ms", "expected at least 1 µs");
  if (!(c.thumb_force_setpoint_n > 0))
    throw InputError(hsrc, 0, "control.thumb_force_setpoint_g", "expected a positive setpoint");
  if (!(c.max_fingertip_force_n > c.thumb_force_setpoint_n))
    throw InputError(hsrc, 0, "control.max_fingertip_force_n",
                     "expected a limit above the thumb force setpoint");
  if (!(c.max_tendon_tension_n > 0))
    throw InputError(hsrc, 0, "control.max_tendon_tension_n", "expected a positive limit");
  if (!(c.output_clamp_deg > 0))
    throw InputError(hsrc, 0, "control.output_clamp_deg", "expected a positive clamp");
  if (!(c.kp_deg_per_n >= 0) || !(c.kd_deg_s_per_n >= 0))
    throw InputError(hsrc, 0, "control.kp_deg_per_n", "expected non-negative gains");
  t.force_setpoint_mn =
      to_int32(c.thumb_force_setpoint_n * 1e3, hsrc, "control.thumb_force_setpoint_g", "setpoint");
  // deg/N is numerically mdeg/mN; the D gain is applied per loop step, kd/T.
  t.kp_mdeg_per_mn_q16 = to_q16(c.kp_deg_per_n, hsrc, "control.kp_deg_per_n");
  t.kd_mdeg_s_per_mn_q16 = to_q16(c.kd_deg_s_per_n, hsrc, "control.kd_deg_s_per_n");
  t.kd_per_step_mdeg_per_mn_q16 =
      to_q16(c.kd_deg_s_per_n / c.loop_period_s, hsrc, "control.kd_deg_s_per_n");
  t.output_clamp_mdeg =
      to_int32(c.output_clamp_deg * 1e3, hsrc, "control.output_clamp_deg", "clamp");
  return t;
}

SafetyLimits safety_limits(const model::Control& c, const ThumbControl& t,
                           const std::string& hsrc) {
  SafetyLimits s;
  s.max_fingertip_force_mn =
      to_int32(c.max_fingertip_force_n * 1e3, hsrc, "control.max_fingertip_force_n", "force limit");
  s.max_tendon_tension_mn =
      to_int32(c.max_tendon_tension_n * 1e3, hsrc, "control.max_tendon_tension_n", "tension limit");
  if (s.max_fingertip_force_mn >= kThumbErrorLimitMn || t.force_setpoint_mn >= kThumbErrorLimitMn)
    throw InputError(hsrc, 0, "control.max_fingertip_force_n", "expected a limit below 16 kN");
  return s;
}

// The thumb's finger, servo and sensor (the values are left at their defaults): found by name
// wherever it sits in the finger list (Sec. III.C); a hand without one gets no force-control
// section, only the safety limits.
std::optional<ThumbControl> thumb_indices(const model::Hand& hand,
                                          const std::vector<FingerParams>& fingers,
                                          const std::string& hsrc) {
  const int thumb = model::grasp::thumb_index(hand);
  if (thumb < 0) return std::nullopt;
  const int sensor = hand.sensor_index(hand.fingers[thumb].sensor);
  if (sensor < 0)
    throw InputError(hsrc, 0, "fingers[" + std::to_string(thumb) + "].sensor",
                     "the thumb needs a fingertip sensor for its force control");
  ThumbControl t;
  t.finger = thumb;
  t.servo = fingers[thumb].servo;
  t.sensor = sensor;
  return t;
}

PalmFoldTable palm_fold_table(const FirmwareInputs& in, const std::vector<ServoParams>& servos) {
  const model::Hand& hand = in.hand;
  const std::string& hsrc = in.hand_source;
  PalmFoldTable p;
  p.servo = hand.servo_index(hand.palm.servo);
  if (p.servo < 0)
    throw InputError(hsrc, 0, "palm.servo",
                     "no servo named '" + comment_safe(hand.palm.servo) + "'");
  p.frame_names = names_of(hand.palm.frames, [](const auto& f) { return f.name; });
  p.frame_ids = identifiers(p.frame_names, "palm.frames", hsrc);
  const ServoParams& so = servos[p.servo];
  // The one pulse mapping (model/palm/servo_map.hpp) on the whole-µs ends the header states
  // (HAND_SERVO_*_PULSE_MIN/MAX_US), so the table and hand_servo_wind_mdeg_to_pulse_us agree.
  model::Servo ends = hand.servos[p.servo];
  ends.pulse_min_us = so.pulse_min_us;
  ends.pulse_max_us = so.pulse_max_us;
  const model::ServoMap map(ends);
  const auto& rows = in.palm->rows;
  if (rows.size() < 2) throw InputError(hsrc, 0, "palm", "the palm table has fewer than 2 rows");
  for (size_t r = 0; r < rows.size(); ++r) {
    const auto& row = rows[r];
    if (row.frame_angles_rad.size() != hand.palm.frames.size())
      throw std::logic_error("palm table row has the wrong number of frame angles");
    // servo_angle_rad is a release angle: 0 = tendons fully wound, the servo's winding end.
    const double pulse = map.pulse_at_release_us(row.servo_angle_rad);
    if (!(pulse >= so.pulse_min_us - 0.5 && pulse <= so.pulse_max_us + 0.5))
      throw InputError(hsrc, 0, "palm.servo",
                       "the palm needs more servo travel than the palm servo has");
    p.pulse_us.push_back(to_int32(pulse, hsrc, "palm.servo", "palm pulse"));
    p.release_um.push_back(to_int32(row.tendon_release_m * 1e6, hsrc, "palm", "release"));
    for (double a : row.frame_angles_rad) {
      if (!std::isfinite(a)) throw std::logic_error("palm table: non-finite frame angle");
      p.angle_mdeg.push_back(to_int32(a * kRadToMdeg, hsrc, "palm", "frame angle"));
    }
    if (r > 0 && (p.pulse_us[r] - p.pulse_us[r - 1]) * so.direction >= 0)
      throw InputError("", 0, "palm_rows",
                       "palm rows " + std::to_string(r - 1) + " and " + std::to_string(r) +
                           " round to pulses that are not strictly monotone; use fewer rows");
  }
  return p;
}

Provenance provenance(const FirmwareInputs& in, const HeaderOptions& opt) {
  Provenance p;
  p.hand_name = in.hand.name;
  p.hand_source = in.hand_source;
  p.calibration_source = in.calibration_source;
  p.calibration_tool_version = in.calibration.tool_version;
  p.generator_version = kVersion;
  p.table_points = opt.table_points;
  p.palm_rows = opt.palm_rows;
  p.canonical_inputs = canonical_firmware_inputs(in, opt);
  p.source_hash = io::sha256_hex(p.canonical_inputs);
  return p;
}

}  // namespace

int32_t to_q16(double value, const std::string& source, const std::string& key) {
  const double q = std::round(value * 65536.0);
  if (!std::isfinite(q) || q > std::numeric_limits<int32_t>::max() ||
      q < -double(std::numeric_limits<int32_t>::max()))
    throw InputError(source, 0, key,
                     "value " + std::to_string(value) +
                         " overflows Q16.16 (expected |value| < 32768 in the header's units)");
  if (value != 0 && q == 0)
    throw InputError(source, 0, key,
                     "value " + std::to_string(value) +
                         " is below the Q16.16 resolution (1/65536 in the header's units)");
  return static_cast<int32_t>(q);
}

std::string canonical_firmware_inputs(const FirmwareInputs& in, const HeaderOptions& opt) {
  std::ostringstream s;
  s << "foldhand.firmware-inputs/" << kHeaderSchemaVersion << "\n";
  s << "table_points: " << opt.table_points << "\npalm_rows: " << opt.palm_rows
    << "\nmax_table_error_percent_fs: " << opt.max_table_error_percent_fs << "\n";
  s << "--- hand\n" << model::hand_to_yaml(in.hand);
  s << "--- calibration\n" << calibrate::calibration_to_json(in.calibration);
  return s.str();
}

// The checks run in the order the inputs are read (options, names, sensors, servos, fingers,
// control, palm), so the first error reported is the first one a user would fix.
FirmwareParams compute_firmware_params(const FirmwareInputs& in, const HeaderOptions& opt) {
  const model::Hand& hand = in.hand;
  const std::string& hsrc = in.hand_source;
  check_options(opt);
  check_counts(hand, hsrc);
  const auto sensor_ids =
      identifiers(names_of(hand.sensors, [](const auto& s) { return s.name; }), "sensors", hsrc);
  const auto servo_ids =
      identifiers(names_of(hand.servos, [](const auto& s) { return s.name; }), "servos", hsrc);
  const auto finger_ids =
      identifiers(names_of(hand.fingers, [](const auto& f) { return f.name; }), "fingers", hsrc);

  FirmwareParams p;
  p.sensors = sensors_params(in, opt, sensor_ids);
  for (size_t i = 0; i < hand.servos.size(); ++i)
    p.servos.push_back(servo_params(hand.servos[i], i, servo_ids[i], hsrc));
  for (size_t i = 0; i < hand.fingers.size(); ++i)
    p.fingers.push_back(finger_params(hand, i, finger_ids[i], p.servos, hsrc));
  const std::optional<ThumbControl> thumb = thumb_indices(hand, p.fingers, hsrc);
  ThumbControl control = control_values(hand.control, hsrc);
  p.safety = safety_limits(hand.control, control, hsrc);
  if (thumb) {
    control.finger = thumb->finger;
    control.servo = thumb->servo;
    control.sensor = thumb->sensor;
    p.thumb = control;
  }

  // A palm that does not fold (no palm servo: a fixed palm) has no table, whatever was passed.
  const std::string refusal = model::palm_fold_refusal(hand);
  p.palm_folds = refusal.empty();
  if (in.palm && p.palm_folds)
    p.palm = palm_fold_table(in, p.servos);
  else
    p.palm_absent_reason = !refusal.empty()       ? refusal
                           : in.palm_note.empty() ? "no palm table was given"
                                                  : in.palm_note;
  p.provenance = provenance(in, opt);
  return p;
}

}  // namespace foldhand::firmware
