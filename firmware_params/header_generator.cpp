// Renders hand_params.h. Every value is validated and converted here, at the edge between the SI
// model and the firmware's integer units; the C text is assembled only after all checks passed.
#include "firmware_params/header_generator.hpp"

#include "model/grasp/grasp_configuration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "calibrate/coverage.hpp"
#include "firmware_params/c_identifier.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/io/input_error.hpp"
#include "model/io/sha256.hpp"
#include "model/io/version.hpp"
#include "model/palm/palm_folds.hpp"
#include "model/palm/servo_map.hpp"

namespace foldhand::firmware {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadToMdeg = 180000.0 / kPi;
constexpr int32_t kErrorLimitMn = 1 << 24;  // PD error clamp: keeps Q16 products inside int64

std::string lower(std::string s) {
  for (char& c : s)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return s;
}

// Fixed-point decimal text for comments (the same on every host).
std::string decimal(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

std::string pad2(int i) {
  return (i < 10 ? "0" : "") + std::to_string(i);
}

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

struct ServoOut {
  std::string id;
  int32_t channel, pmin, pneu, pmax, period, direction, travel_mdeg, mdeg_per_us_q16,
      us_per_deg_q16;
};

struct FingerOut {
  std::string id;
  int servo, sensor;
  int32_t pulley_um, stroke_um, um_per_us_q16, us_per_um_q16;
};

class Text {
 public:
  Text& operator<<(const std::string& s) {
    out_ += s;
    return *this;
  }
  Text& operator<<(long long v) {
    out_ += std::to_string(v);
    return *this;
  }
  void define(const std::string& name, long long value, const std::string& comment = "") {
    std::string v = value < 0 ? "(" + std::to_string(value) + ")" : std::to_string(value);
    line("#define " + name + " " + v, comment);
  }
  void define_raw(const std::string& name, const std::string& value,
                  const std::string& comment = "") {
    line("#define " + name + " " + value, comment);
  }
  void line(const std::string& code, const std::string& comment = "") {
    out_ += code;
    if (!comment.empty()) out_ += " /* " + comment + " */";
    out_ += "\n";
  }
  void assert_(const std::string& cond, const std::string& msg) {
    out_ += "HAND_STATIC_ASSERT(" + cond + ", \"" + comment_safe(msg) + "\");\n";
  }
  template <typename V>
  void array(const std::string& type, const std::string& name, const V& values,
             const std::string& count_macro) {
    out_ += "static const " + type + " " + name + "[] = {";
    for (size_t i = 0; i < values.size(); ++i) {
      out_ += (i ? ", " : "");
      out_ += values[i];
    }
    out_ += "};\n";
    assert_("sizeof(" + name + ") / sizeof(" + name + "[0]) == " + count_macro,
            name + " has " + count_macro + " entries");
  }
  const std::string& str() const { return out_; }

 private:
  std::string out_;
};

template <typename T>
std::vector<std::string> strs(const std::vector<T>& v) {
  std::vector<std::string> s;
  for (const auto& x : v) s.push_back(std::to_string(x));
  return s;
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

GeneratedHeader generate_hand_params_header(const FirmwareInputs& in, const HeaderOptions& opt) {
  const model::Hand& hand = in.hand;
  const std::string& hsrc = in.hand_source;
  const std::string& csrc = in.calibration_source;
  if (opt.table_points != 17 && opt.table_points != 33)
    throw InputError("", 0, "--table-points",
                     "expected 17 or 33, got " + std::to_string(opt.table_points));
  if (opt.palm_rows < 2 || opt.palm_rows > 256)
    throw InputError("", 0, "--palm-rows", "expected 2…256 rows");

  GeneratedHeader g;

  // ---------------------------------------------------------------- sensors and calibration
  std::vector<std::string> sensor_names, servo_names, finger_names, frame_names;
  for (const auto& s : hand.sensors) sensor_names.push_back(s.name);
  for (const auto& s : hand.servos) servo_names.push_back(s.name);
  for (const auto& f : hand.fingers) finger_names.push_back(f.name);
  for (const auto& f : hand.palm.frames) frame_names.push_back(f.name);
  if (hand.sensors.empty() || hand.sensors.size() > 255)
    throw InputError(hsrc, 0, "sensors", "expected 1…255 sensors");
  if (hand.servos.empty() || hand.servos.size() > 255)
    throw InputError(hsrc, 0, "servos", "expected 1…255 servos");
  if (hand.fingers.empty() || hand.fingers.size() > 255)
    throw InputError(hsrc, 0, "fingers", "expected 1…255 fingers (the thumb first)");
  const auto sensor_ids = identifiers(sensor_names, "sensors", hsrc);
  const auto servo_ids = identifiers(servo_names, "servos", hsrc);
  const auto finger_ids = identifiers(finger_names, "fingers", hsrc);

  // Covered, on the hand's front end: the one check `calibrate check` runs too.
  calibrate::require_coverage(calibrate::check_coverage(hand, hsrc, in.calibration, {}), csrc);
  for (size_t i = 0; i < hand.sensors.size(); ++i) {
    const auto& s = hand.sensors[i];
    const calibrate::SensorCalibration* cal = in.calibration.find(s.name);
    const std::string key = "sensors[" + s.name + "]";
    ForceTable t = build_force_table(*cal, opt.table_points, csrc);
    if (t.max_error_percent_fs > opt.max_table_error_percent_fs)
      throw InputError(csrc, 0, key + ".parameters",
                       "a " + std::to_string(opt.table_points) +
                           "-point table reproduces the "
                           "curve only to " +
                           std::to_string(t.max_error_percent_fs) + " % FS (at code " +
                           std::to_string(t.worst_code) + "); expected at most " +
                           std::to_string(opt.max_table_error_percent_fs) + " % FS");
    g.force_tables.push_back(std::move(t));
    g.sensor_names.push_back(s.name);
  }

  // ---------------------------------------------------------------- servos
  std::vector<ServoOut> servos;
  for (size_t i = 0; i < hand.servos.size(); ++i) {
    const auto& s = hand.servos[i];
    const std::string k = "servos[" + std::to_string(i) + "].";
    ServoOut o;
    o.id = servo_ids[i];
    if (s.channel < 0 || s.channel > 255)
      throw InputError(hsrc, 0, k + "channel", "expected a channel 0…255");
    o.channel = s.channel;
    if (!(s.period_us >= 1 && s.period_us <= 65535))
      throw InputError(hsrc, 0, k + "period_us",
                       "expected a PWM period of 1…65535 µs (16-bit timer at 1 µs per tick), got " +
                           std::to_string(s.period_us));
    o.period = to_int32(s.period_us, hsrc, k + "period_us", "period");
    auto pulse = [&](double v, const char* name) {
      if (!(v > 0 && v <= s.period_us))
        throw InputError(hsrc, 0, k + name,
                         "pulse " + std::to_string(v) + " µs is outside the timer period (0, " +
                             std::to_string(s.period_us) + "] µs");
      return to_int32(v, hsrc, k + name, "pulse");
    };
    o.pmin = pulse(s.pulse_min_us, "pulse_min_us");
    o.pneu = pulse(s.pulse_neutral_us, "pulse_neutral_us");
    o.pmax = pulse(s.pulse_max_us, "pulse_max_us");
    if (!(o.pmin < o.pneu && o.pneu < o.pmax))
      throw InputError(hsrc, 0, k + "pulse_neutral_us",
                       "expected pulse_min_us < pulse_neutral_us < pulse_max_us (whole µs), got " +
                           std::to_string(o.pmin) + ", " + std::to_string(o.pneu) + ", " +
                           std::to_string(o.pmax));
    if (s.direction != 1 && s.direction != -1)
      throw InputError(hsrc, 0, k + "direction", "expected +1 or -1");
    o.direction = s.direction;
    if (!(s.travel_rad > 0 && s.travel_rad <= 4 * kPi))
      throw InputError(hsrc, 0, k + "travel_deg", "expected a travel in (0, 720] degrees");
    o.travel_mdeg = to_int32(s.travel_rad * kRadToMdeg, hsrc, k + "travel_deg", "travel");
    const double span = o.pmax - o.pmin;
    o.mdeg_per_us_q16 = to_q16(s.travel_rad * kRadToMdeg / span, hsrc, k + "travel_deg");
    // µs per whole degree keeps ~6 significant digits (µs per mdeg would keep ~3).
    o.us_per_deg_q16 = to_q16(span / (s.travel_rad * kRadToMdeg / 1000.0), hsrc, k + "travel_deg");
    servos.push_back(o);
  }

  // ---------------------------------------------------------------- fingers
  std::vector<FingerOut> fingers;
  for (size_t i = 0; i < hand.fingers.size(); ++i) {
    const auto& f = hand.fingers[i];
    const std::string k = "fingers[" + std::to_string(i) + "].";
    FingerOut o;
    o.id = finger_ids[i];
    o.servo = hand.servo_index(f.servo);
    if (o.servo < 0)
      throw InputError(hsrc, 0, k + "servo", "no servo named '" + comment_safe(f.servo) + "'");
    o.sensor = f.sensor.empty() ? -1 : hand.sensor_index(f.sensor);
    if (!f.sensor.empty() && o.sensor < 0)
      throw InputError(hsrc, 0, k + "sensor", "no sensor named '" + comment_safe(f.sensor) + "'");
    if (!(f.tendon_pulley_radius_m > 0 && f.tendon_pulley_radius_m < 1))
      throw InputError(hsrc, 0, k + "tendon_pulley_radius_mm", "expected a positive radius");
    const auto& s = hand.servos[o.servo];
    const ServoOut& so = servos[o.servo];
    // The whole travel wound on the finger's pulley (model/palm/servo_map.hpp).
    const double stroke_um = model::pulley_tendon_m(s.travel_rad, f.tendon_pulley_radius_m) * 1e6;
    o.pulley_um = to_int32(f.tendon_pulley_radius_m * 1e6, hsrc, k + "tendon_pulley_radius_mm",
                           "pulley radius");
    o.stroke_um = to_int32(stroke_um, hsrc, k + "tendon_pulley_radius_mm", "tendon stroke");
    const double span = so.pmax - so.pmin;
    o.um_per_us_q16 = to_q16(stroke_um / span, hsrc, k + "tendon_pulley_radius_mm");
    o.us_per_um_q16 = to_q16(span / stroke_um, hsrc, k + "tendon_pulley_radius_mm");
    fingers.push_back(o);
  }

  // ---------------------------------------------------------------- thumb force control
  const auto& c = hand.control;
  // The force-controlled finger is the thumb, found by name wherever it sits in the finger list
  // (Sec. III.C); a hand without one gets no force-control section, only the safety limits.
  const int thumb = model::grasp::thumb_index(hand);
  const int thumb_sensor = thumb < 0 ? -1 : hand.sensor_index(hand.fingers[thumb].sensor);
  if (thumb >= 0 && thumb_sensor < 0)
    throw InputError(hsrc, 0, "fingers[" + std::to_string(thumb) + "].sensor",
                     "the thumb needs a fingertip sensor for its force control");
  if (!(c.loop_period_s > 0 && c.loop_period_s <= 1))
    throw InputError(hsrc, 0, "control.loop_period_ms", "expected a loop period in (0, 1000] ms");
  const int32_t loop_us = to_int32(c.loop_period_s * 1e6, hsrc, "control.loop_period_ms", "period");
  if (loop_us < 1) throw InputError(hsrc, 0, "control.loop_period_ms", "expected at least 1 µs");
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
  const int32_t setpoint_mn =
      to_int32(c.thumb_force_setpoint_n * 1e3, hsrc, "control.thumb_force_setpoint_g", "setpoint");
  // deg/N is numerically mdeg/mN; the D gain is applied per loop step, kd/T.
  const int32_t kp_q16 = to_q16(c.kp_deg_per_n, hsrc, "control.kp_deg_per_n");
  const int32_t kd_q16 = to_q16(c.kd_deg_s_per_n, hsrc, "control.kd_deg_s_per_n");
  const int32_t kd_step_q16 =
      to_q16(c.kd_deg_s_per_n / c.loop_period_s, hsrc, "control.kd_deg_s_per_n");
  const int32_t clamp_mdeg =
      to_int32(c.output_clamp_deg * 1e3, hsrc, "control.output_clamp_deg", "clamp");
  const int32_t max_tip_mn =
      to_int32(c.max_fingertip_force_n * 1e3, hsrc, "control.max_fingertip_force_n", "force limit");
  const int32_t max_tension_mn =
      to_int32(c.max_tendon_tension_n * 1e3, hsrc, "control.max_tendon_tension_n", "tension limit");
  if (max_tip_mn >= kErrorLimitMn || setpoint_mn >= kErrorLimitMn)
    throw InputError(hsrc, 0, "control.max_fingertip_force_n", "expected a limit below 16 kN");

  // ---------------------------------------------------------------- palm
  struct PalmOut {
    int servo;
    std::vector<std::string> frame_ids;
    std::vector<int32_t> pulse_us, release_um;
    std::vector<int32_t> angle_mdeg;  // row-major rows × frames
  };
  std::optional<PalmOut> palm;
  // A palm that does not fold (no palm servo: a fixed palm) has no table, whatever was passed.
  const std::string palm_refusal = model::palm_fold_refusal(hand);
  if (in.palm && palm_refusal.empty()) {
    PalmOut p;
    p.servo = hand.servo_index(hand.palm.servo);
    if (p.servo < 0)
      throw InputError(hsrc, 0, "palm.servo",
                       "no servo named '" + comment_safe(hand.palm.servo) + "'");
    p.frame_ids = identifiers(frame_names, "palm.frames", hsrc);
    const ServoOut& so = servos[p.servo];
    // The one pulse mapping (model/palm/servo_map.hpp) on the whole-µs ends the header states
    // (HAND_SERVO_*_PULSE_MIN/MAX_US), so the table and hand_servo_wind_mdeg_to_pulse_us agree.
    model::Servo ends = hand.servos[p.servo];
    ends.pulse_min_us = so.pmin;
    ends.pulse_max_us = so.pmax;
    const model::ServoMap map(ends);
    const auto& rows = in.palm->rows;
    if (rows.size() < 2) throw InputError(hsrc, 0, "palm", "the palm table has fewer than 2 rows");
    for (size_t r = 0; r < rows.size(); ++r) {
      const auto& row = rows[r];
      if (row.frame_angles_rad.size() != hand.palm.frames.size())
        throw std::logic_error("palm table row has the wrong number of frame angles");
      // servo_angle_rad is a release angle: 0 = tendons fully wound, the servo's winding end.
      const double pulse = map.pulse_at_release_us(row.servo_angle_rad);
      if (!(pulse >= so.pmin - 0.5 && pulse <= so.pmax + 0.5))
        throw InputError(hsrc, 0, "palm.servo",
                         "the palm needs more servo travel than the palm servo has");
      p.pulse_us.push_back(to_int32(pulse, hsrc, "palm.servo", "palm pulse"));
      p.release_um.push_back(to_int32(row.tendon_release_m * 1e6, hsrc, "palm", "release"));
      for (double a : row.frame_angles_rad) {
        if (!std::isfinite(a)) throw std::logic_error("palm table: non-finite frame angle");
        p.angle_mdeg.push_back(to_int32(a * kRadToMdeg, hsrc, "palm", "frame angle"));
      }
      if (r > 0 && (p.pulse_us[r] - p.pulse_us[r - 1]) * so.direction >= 0)
        throw InputError("", 0, "--palm-rows",
                         "palm rows " + std::to_string(r - 1) + " and " + std::to_string(r) +
                             " round to pulses that are not strictly monotone; use fewer rows");
    }
    palm = std::move(p);
  }

  // ---------------------------------------------------------------- hash
  g.canonical_inputs = canonical_firmware_inputs(in, opt);
  g.source_hash = io::sha256_hex(g.canonical_inputs);
  g.has_palm = palm.has_value();

  // ================================================================ render
  Text t;
  t << "/*\n"
    << " * hand_params.h: STM32F103 parameters of the hand \"" << comment_safe(hand.name) << "\".\n"
    << " * GENERATED by foldhand " << comment_safe(kVersion)
    << " (foldhand firmware). DO NOT EDIT: regenerate from the inputs.\n"
    << " *   hand:        " << comment_safe(hsrc) << "\n"
    << " *   calibration: " << comment_safe(csrc) << " (fitted by foldhand "
    << comment_safe(in.calibration.tool_version) << ")\n"
    << " *   options:     " << static_cast<long long>(opt.table_points)
    << " force-table points per sensor, " << static_cast<long long>(opt.palm_rows) << " palm rows\n"
    << " * No timestamp: the same inputs give the same bytes. HAND_PARAMS_SOURCE_HASH is the\n"
    << " * SHA-256 of the canonical inputs (hand YAML, calibration JSON, options).\n"
    << " * Units are part of every name: _MN millinewton, _UN micronewton, _US microsecond,\n"
    << " * _UM micrometre, _MDEG millidegree, _COUNTS ADC counts; compound units read as written\n"
    << " * (_MDEG_PER_MN, _MDEG_S_PER_MN, _US_PER_DEG: per whole degree); _Q16 marks signed\n"
    << " * Q16.16 (value x 65536). No force is negative: ADC_MIN starts at a force >= 0.\n"
    << " * C99 and C++; layout and formats: firmware_params/README.md in foldhand.\n"
    << " */\n"
    << "#ifndef HAND_PARAMS_H\n#define HAND_PARAMS_H\n\n#include <stdint.h>\n\n";
  t.define("HAND_PARAMS_SCHEMA_VERSION", kHeaderSchemaVersion);
  t.define_raw("HAND_PARAMS_SOURCE_HASH", "\"" + g.source_hash + "\"", "sha256, canonical inputs");
  t.define_raw("HAND_PARAMS_SOURCE_HASH32", "UINT32_C(0x" + g.source_hash.substr(0, 8) + ")",
               "first 32 bits of the hash, for a cheap report");
  t.define_raw("HAND_PARAMS_GENERATOR_VERSION", "\"" + comment_safe(kVersion) + "\"");
  t << R"(
/* Compile-time checks: C11 _Static_assert, C++11 static_assert, and for C99 a negative-size
 * array typedef (one per line, so the names never collide). */
#define HAND_CAT_(a, b) a##b
#define HAND_CAT(a, b) HAND_CAT_(a, b)
#if defined(__cplusplus) && __cplusplus >= 201103L
#define HAND_STATIC_ASSERT(cond, msg) static_assert(cond, msg)
#elif defined(__STDC_VERSION__) && __STDC_VERSION__ >= 201112L
#define HAND_STATIC_ASSERT(cond, msg) _Static_assert(cond, msg)
#else
#define HAND_STATIC_ASSERT(cond, msg) \
  typedef char HAND_CAT(hand_static_assert_line_, __LINE__)[(cond) ? 1 : -1]
#endif

/* ---- Fixed point ------------------------------------------------------------------------- */
#define HAND_Q16_ONE 65536
/* a_q16 * x / 2^16, rounded half away from zero; |x| < 2^32. Sign-magnitude, so the result does
 * not depend on how a compiler shifts negative numbers. */
static inline int64_t hand_q16_mul(int32_t a_q16, int64_t x) {
  const int64_t p = (int64_t)a_q16 * x;
  const uint64_t m = ((p < 0 ? (uint64_t)0 - (uint64_t)p : (uint64_t)p) + 32768u) >> 16;
  return p < 0 ? -(int64_t)m : (int64_t)m;
}

)";

  // ---- sensors
  const int np = opt.table_points;
  t << "/* ---- Fingertip sensors: ADC counts -> force ------------------------------------------\n"
       " * Per sensor, HAND_FORCE_TABLE_POINTS nodes at ADC_MIN + i * 2^TABLE_SHIFT counts (force\n"
       " * in mN). hand_adc_to_force_mn clamps a code to [ADC_MIN, ADC_MAX], interpolates with "
       "one\n"
       " * multiply and one shift, and returns HAND_FORCE_SATURATED_MN at or above "
       "ADC_SATURATION.\n"
       " * TABLE_MAX_ERROR_UN: largest deviation from the fitted curve over the valid range (uN). "
       "*/\n";
  t.define("HAND_SENSOR_COUNT", static_cast<long long>(hand.sensors.size()));
  t.define("HAND_FORCE_TABLE_POINTS", np);
  t.define_raw("HAND_FORCE_SATURATED_MN", "INT32_MAX", "reading at or past saturation");
  t.define_raw("HAND_FORCE_INVALID_SENSOR_MN", "INT32_MIN", "no such sensor");
  for (size_t i = 0; i < hand.sensors.size(); ++i) {
    const auto& s = hand.sensors[i];
    const ForceTable& ft = g.force_tables[i];
    const calibrate::SensorCalibration* cal = in.calibration.find(s.name);
    const std::string P = "HAND_SENSOR_" + sensor_ids[i];
    t << "\n/* sensor " << static_cast<long long>(i) << ": \"" << comment_safe(s.name)
      << "\" on finger \"" << comment_safe(s.finger) << "\", " << comment_safe(s.model)
      << "; calibration model " << comment_safe(cal->model)
      << (ft.least_squares ? ", least-squares nodes" : ", sampled nodes") << "\n"
      << " *   fitted " << comment_safe(cal->date.empty() ? "undated" : "on logs of " + cal->date)
      << " by foldhand " << comment_safe(cal->fit_tool_version) << ", RMSE "
      << decimal(cal->metrics.rmse_n * 1e3, 1) << " mN ("
      << decimal(cal->metrics.rmse_percent_fs, 3) << " % of the calibrated range), "
      << static_cast<long long>(cal->metrics.samples_used) << " samples\n";
    for (size_t k = 0; k < cal->input_files.size(); ++k)
      t << " *   log " << comment_safe(cal->input_files[k]) << " sha256 "
        << comment_safe(k < cal->input_sha256.size() ? cal->input_sha256[k] : "") << "\n";
    if (ft.clamped_below_zero)
      t << " *   the fitted curve is " << decimal(ft.curve_at_adc_min_n * 1e3, 1) << " mN at code "
        << static_cast<long long>(cal->adc_min)
        << ": ADC_MIN is raised to the first code with a force >= 0 (lower codes read as it)\n";
    t << " */\n";
    t.define(P, static_cast<long long>(i));
    t.define(P + "_ADC_MIN_COUNTS", ft.adc_min);
    t.define(P + "_ADC_MAX_COUNTS", ft.adc_max);
    t.define(P + "_ADC_SATURATION_COUNTS", ft.adc_saturation);
    t.define(P + "_TABLE_SHIFT", ft.shift);
    t.define(P + "_RATED_FULL_SCALE_MN",
             to_int32(s.full_scale_n * 1e3, hsrc, "sensors[" + s.name + "].full_scale_n",
                      "rated full scale"),
             "the sensor's rating (hand file)");
    t.define(P + "_CALIBRATED_MAX_MN",
             to_int32(cal->full_scale_n * 1e3, csrc, "sensors[" + s.name + "].full_scale_n",
                      "calibrated range"),
             "largest force of the calibration data");
    t.define(P + "_TABLE_MAX_ERROR_UN", static_cast<long long>(std::ceil(ft.max_error_n * 1e6)));
    const long long cell_limit =
        ft.shift == 0 ? 2147483647LL
                      : std::min<long long>(2147483647LL, 4294967295LL / ((1LL << ft.shift) - 1));
    t.define(P + "_CELL_LIMIT_MN", cell_limit, "largest cell step the 32-bit product allows");
    std::vector<std::string> node_macros;
    for (int k = 0; k < np; ++k) {
      const std::string m = "HAND_FT_" + sensor_ids[i] + "_" + pad2(k) + "_MN";
      t.define(m, ft.values_mn[k]);
      node_macros.push_back(m);
    }
    t.array("int32_t", "hand_force_table_" + lower(sensor_ids[i]) + "_mn", node_macros,
            "HAND_FORCE_TABLE_POINTS");
    t.assert_(P + "_ADC_MIN_COUNTS < " + P + "_ADC_MAX_COUNTS && " + P + "_ADC_MAX_COUNTS < " + P +
                  "_ADC_SATURATION_COUNTS && " + P + "_ADC_SATURATION_COUNTS <= 65535",
              "sensor " + sensor_ids[i] + ": ADC_MIN < ADC_MAX < ADC_SATURATION");
    t.assert_(P + "_ADC_MIN_COUNTS + (HAND_FORCE_TABLE_POINTS - 1) * (1L << " + P +
                  "_TABLE_SHIFT) >= " + P + "_ADC_MAX_COUNTS",
              "sensor " + sensor_ids[i] + ": the table covers the valid range");
    t.assert_(node_macros[0] + " >= 0", "sensor " + sensor_ids[i] + ": no negative force");
    for (int k = 0; k + 1 < np; ++k)
      t.assert_(node_macros[k] + " <= " + node_macros[k + 1] + " && (long long)" +
                    node_macros[k + 1] + " - " + node_macros[k] + " <= " + P + "_CELL_LIMIT_MN",
                "sensor " + sensor_ids[i] + " table monotone, cell " + std::to_string(k));
  }
  {
    std::vector<std::string> ptrs, lo, hi, sat, sh;
    for (size_t i = 0; i < hand.sensors.size(); ++i) {
      const std::string P = "HAND_SENSOR_" + sensor_ids[i];
      ptrs.push_back("hand_force_table_" + lower(sensor_ids[i]) + "_mn");
      lo.push_back(P + "_ADC_MIN_COUNTS");
      hi.push_back(P + "_ADC_MAX_COUNTS");
      sat.push_back(P + "_ADC_SATURATION_COUNTS");
      sh.push_back(P + "_TABLE_SHIFT");
    }
    t << "\n";
    t.array("int32_t* const", "hand_force_tables_mn", ptrs, "HAND_SENSOR_COUNT");
    t.array("uint16_t", "hand_sensor_adc_min_counts", lo, "HAND_SENSOR_COUNT");
    t.array("uint16_t", "hand_sensor_adc_max_counts", hi, "HAND_SENSOR_COUNT");
    t.array("uint16_t", "hand_sensor_adc_saturation_counts", sat, "HAND_SENSOR_COUNT");
    t.array("uint8_t", "hand_sensor_table_shift", sh, "HAND_SENSOR_COUNT");
  }
  t << R"(
/* Force in mN for an ADC code of `sensor`; HAND_FORCE_SATURATED_MN when saturated,
 * HAND_FORCE_INVALID_SENSOR_MN for an unknown sensor. */
static inline int32_t hand_adc_to_force_mn(uint8_t sensor, uint16_t adc) {
  const int32_t* table;
  uint32_t a, d, i, f, shift, step;
  if (sensor >= HAND_SENSOR_COUNT) return HAND_FORCE_INVALID_SENSOR_MN;
  if (adc >= hand_sensor_adc_saturation_counts[sensor]) return HAND_FORCE_SATURATED_MN;
  table = hand_force_tables_mn[sensor];
  a = adc;
  if (a < hand_sensor_adc_min_counts[sensor]) a = hand_sensor_adc_min_counts[sensor];
  if (a > hand_sensor_adc_max_counts[sensor]) a = hand_sensor_adc_max_counts[sensor];
  shift = hand_sensor_table_shift[sensor];
  d = a - hand_sensor_adc_min_counts[sensor];
  i = d >> shift;
  f = d & ((UINT32_C(1) << shift) - 1u);
  if (i >= (uint32_t)(HAND_FORCE_TABLE_POINTS - 1)) return table[HAND_FORCE_TABLE_POINTS - 1];
  step = (uint32_t)(table[i + 1] - table[i]); /* >= 0: the table is monotone */
  return table[i] + (int32_t)((step * f) >> shift);
}

)";

  // ---- servos
  t << "/* ---- Servos "
       "-----------------------------------------------------------------------------\n"
       " * PWM pulse widths in us (1 us timer ticks). The winding angle is 0 at the released end "
       "of\n"
       " * the travel (PULSE_MIN for DIRECTION +1, PULSE_MAX for -1) and TRAVEL_MDEG at the other. "
       "*/\n";
  t.define("HAND_SERVO_COUNT", static_cast<long long>(servos.size()));
  for (size_t i = 0; i < servos.size(); ++i) {
    const ServoOut& o = servos[i];
    const std::string P = "HAND_SERVO_" + o.id;
    t << "/* servo " << static_cast<long long>(i) << ": \"" << comment_safe(hand.servos[i].name)
      << "\", " << comment_safe(hand.servos[i].model) << " */\n";
    t.define(P, static_cast<long long>(i));
    t.define(P + "_CHANNEL", o.channel);
    t.define(P + "_PULSE_MIN_US", o.pmin);
    t.define(P + "_PULSE_NEUTRAL_US", o.pneu);
    t.define(P + "_PULSE_MAX_US", o.pmax);
    t.define(P + "_PERIOD_US", o.period);
    t.define(P + "_DIRECTION", o.direction, "+1: a longer pulse winds the tendon");
    t.define(P + "_TRAVEL_MDEG", o.travel_mdeg);
    t.define(P + "_MDEG_PER_US_Q16", o.mdeg_per_us_q16);
    t.define(P + "_US_PER_DEG_Q16", o.us_per_deg_q16);
    t.assert_("0 < " + P + "_PULSE_MIN_US && " + P + "_PULSE_MIN_US < " + P +
                  "_PULSE_NEUTRAL_US && " + P + "_PULSE_NEUTRAL_US < " + P + "_PULSE_MAX_US && " +
                  P + "_PULSE_MAX_US <= " + P + "_PERIOD_US && " + P + "_PERIOD_US <= 65535",
              "servo " + o.id + ": 0 < min < neutral < max <= period <= 65535 us");
    t.assert_(P + "_DIRECTION == 1 || " + P + "_DIRECTION == -1",
              "servo " + o.id + ": direction is +1 or -1");
  }
  {
    std::vector<std::string> ch, mn, ne, mx, pe, di, tr, mpu, upm;
    for (const auto& o : servos) {
      const std::string P = "HAND_SERVO_" + o.id;
      ch.push_back(P + "_CHANNEL");
      mn.push_back(P + "_PULSE_MIN_US");
      ne.push_back(P + "_PULSE_NEUTRAL_US");
      mx.push_back(P + "_PULSE_MAX_US");
      pe.push_back(P + "_PERIOD_US");
      di.push_back(P + "_DIRECTION");
      tr.push_back(P + "_TRAVEL_MDEG");
      mpu.push_back(P + "_MDEG_PER_US_Q16");
      upm.push_back(P + "_US_PER_DEG_Q16");
    }
    t.array("uint8_t", "hand_servo_channel", ch, "HAND_SERVO_COUNT");
    t.array("int32_t", "hand_servo_pulse_min_us", mn, "HAND_SERVO_COUNT");
    t.array("int32_t", "hand_servo_pulse_neutral_us", ne, "HAND_SERVO_COUNT");
    t.array("int32_t", "hand_servo_pulse_max_us", mx, "HAND_SERVO_COUNT");
    t.array("int32_t", "hand_servo_period_us", pe, "HAND_SERVO_COUNT");
    t.array("int8_t", "hand_servo_direction", di, "HAND_SERVO_COUNT");
    t.array("int32_t", "hand_servo_travel_mdeg", tr, "HAND_SERVO_COUNT");
    t.array("int32_t", "hand_servo_mdeg_per_us_q16", mpu, "HAND_SERVO_COUNT");
    t.array("int32_t", "hand_servo_us_per_deg_q16", upm, "HAND_SERVO_COUNT");
  }
  t << R"(
/* Clamps a pulse to [PULSE_MIN, PULSE_MAX] and returns its distance (us) from the released end. */
static inline int32_t hand_servo_wind_us_(uint8_t servo, int32_t pulse_us) {
  const int32_t lo = hand_servo_pulse_min_us[servo], hi = hand_servo_pulse_max_us[servo];
  if (pulse_us < lo) pulse_us = lo;
  if (pulse_us > hi) pulse_us = hi;
  return hand_servo_direction[servo] > 0 ? pulse_us - lo : hi - pulse_us;
}
/* Pulse (us) at `wind_us` (clamped to the span) from the released end. */
static inline int32_t hand_servo_pulse_at_us_(uint8_t servo, int64_t wind_us) {
  const int32_t lo = hand_servo_pulse_min_us[servo], hi = hand_servo_pulse_max_us[servo];
  if (wind_us < 0) wind_us = 0;
  if (wind_us > hi - lo) wind_us = hi - lo;
  return hand_servo_direction[servo] > 0 ? lo + (int32_t)wind_us : hi - (int32_t)wind_us;
}
/* Winding angle (mdeg) of a servo at a pulse; 0 for an unknown servo. */
static inline int32_t hand_servo_pulse_to_wind_mdeg(uint8_t servo, int32_t pulse_us) {
  if (servo >= HAND_SERVO_COUNT) return 0;
  return (int32_t)hand_q16_mul(hand_servo_mdeg_per_us_q16[servo],
                               hand_servo_wind_us_(servo, pulse_us));
}
/* Pulse (us) for a winding angle (mdeg, clamped to the travel); 0 (no pulse) for an unknown servo. */
static inline int32_t hand_servo_wind_mdeg_to_pulse_us(uint8_t servo, int32_t wind_mdeg) {
  if (servo >= HAND_SERVO_COUNT) return 0;
  if (wind_mdeg < 0) wind_mdeg = 0;
  if (wind_mdeg > hand_servo_travel_mdeg[servo]) wind_mdeg = hand_servo_travel_mdeg[servo];
  /* us x 1000 (exact to 1/2 of its unit), then rounded to whole us: all terms are >= 0 here. */
  return hand_servo_pulse_at_us_(
      servo, ((int32_t)hand_q16_mul(hand_servo_us_per_deg_q16[servo], wind_mdeg) + 500) / 1000);
}

)";

  // ---- fingers
  t << "/* ---- Fingers: servo pulse <-> tendon travel "
       "-------------------------------------------\n"
       " * Tendon travel is the length wound on the finger servo's pulley from the released end\n"
       " * (pulley radius x winding angle); TENDON_STROKE_UM is the full travel. SENSOR is -1 for "
       "a\n"
       " * finger without a fingertip sensor. */\n";
  t.define("HAND_FINGER_COUNT", static_cast<long long>(fingers.size()));
  for (size_t i = 0; i < fingers.size(); ++i) {
    const FingerOut& o = fingers[i];
    const std::string P = "HAND_FINGER_" + o.id;
    t << "/* finger " << static_cast<long long>(i + 1) << ": \""
      << comment_safe(hand.fingers[i].name) << "\" */\n";
    t.define(P, static_cast<long long>(i));
    t.define_raw(P + "_SERVO", "HAND_SERVO_" + servos[o.servo].id);
    t.define_raw(P + "_SENSOR", o.sensor < 0 ? "(-1)" : "HAND_SENSOR_" + sensor_ids[o.sensor]);
    t.define(P + "_TENDON_PULLEY_RADIUS_UM", o.pulley_um);
    t.define(P + "_TENDON_STROKE_UM", o.stroke_um);
    t.define(P + "_TENDON_UM_PER_US_Q16", o.um_per_us_q16);
    t.define(P + "_US_PER_TENDON_UM_Q16", o.us_per_um_q16);
  }
  {
    std::vector<std::string> sv, se, st, upu, upm;
    for (const auto& o : fingers) {
      const std::string P = "HAND_FINGER_" + o.id;
      sv.push_back(P + "_SERVO");
      se.push_back(P + "_SENSOR");
      st.push_back(P + "_TENDON_STROKE_UM");
      upu.push_back(P + "_TENDON_UM_PER_US_Q16");
      upm.push_back(P + "_US_PER_TENDON_UM_Q16");
    }
    t.array("uint8_t", "hand_finger_servo", sv, "HAND_FINGER_COUNT");
    t.array("int8_t", "hand_finger_sensor", se, "HAND_FINGER_COUNT");
    t.array("int32_t", "hand_finger_tendon_stroke_um", st, "HAND_FINGER_COUNT");
    t.array("int32_t", "hand_finger_tendon_um_per_us_q16", upu, "HAND_FINGER_COUNT");
    t.array("int32_t", "hand_finger_us_per_tendon_um_q16", upm, "HAND_FINGER_COUNT");
  }
  t << R"(
/* Tendon travel (um) wound by a finger's servo at a pulse; 0 for an unknown finger. */
static inline int32_t hand_finger_pulse_to_tendon_um(uint8_t finger, int32_t pulse_us) {
  if (finger >= HAND_FINGER_COUNT) return 0;
  return (int32_t)hand_q16_mul(hand_finger_tendon_um_per_us_q16[finger],
                               hand_servo_wind_us_(hand_finger_servo[finger], pulse_us));
}
/* Pulse (us) winding `tendon_um` (clamped to the stroke); 0 (no pulse) for an unknown finger. */
static inline int32_t hand_finger_tendon_um_to_pulse_us(uint8_t finger, int32_t tendon_um) {
  if (finger >= HAND_FINGER_COUNT) return 0;
  if (tendon_um < 0) tendon_um = 0;
  if (tendon_um > hand_finger_tendon_stroke_um[finger])
    tendon_um = hand_finger_tendon_stroke_um[finger];
  return hand_servo_pulse_at_us_(hand_finger_servo[finger],
                                 hand_q16_mul(hand_finger_us_per_tendon_um_q16[finger], tendon_um));
}

)";

  // ---- thumb force control
  if (thumb >= 0) {
    t << "/* ---- Thumb force control (PD, Sec. III.C) "
         "------------------------------------------------\n"
         " * Each loop: e = SETPOINT - force (mN, clamped to +-ERROR_LIMIT), output = KP * e +\n"
         " * KD_PER_STEP * (e - e_prev) (mdeg of thumb winding per loop, KD_PER_STEP = KD / "
         "period),\n"
         " * clamped to +-OUTPUT_CLAMP. Positive output winds the thumb tendon (more force). deg/N "
         "and\n"
         " * mdeg/mN are the same number. */\n";
    t.define("HAND_THUMB_FORCE_CONTROL_AVAILABLE", 1,
             "1: the thumb's PD below; 0: the hand has no thumb");
    t.define_raw("HAND_THUMB_FINGER", "HAND_FINGER_" + finger_ids[thumb]);
    t.define_raw("HAND_THUMB_SERVO", "HAND_SERVO_" + servos[fingers[thumb].servo].id);
    t.define_raw("HAND_THUMB_SENSOR", "HAND_SENSOR_" + sensor_ids[thumb_sensor]);
    t.define("HAND_THUMB_FORCE_SETPOINT_MN", setpoint_mn, "200 g in the paper");
    t.define("HAND_THUMB_KP_MDEG_PER_MN_Q16", kp_q16);
    t.define("HAND_THUMB_KD_MDEG_S_PER_MN_Q16", kd_q16);
    t.define("HAND_THUMB_KD_PER_STEP_MDEG_PER_MN_Q16", kd_step_q16, "KD / loop period");
    t.define("HAND_THUMB_LOOP_PERIOD_US", loop_us);
    t.define("HAND_THUMB_OUTPUT_CLAMP_MDEG", clamp_mdeg);
    t.define("HAND_THUMB_ERROR_LIMIT_MN", kErrorLimitMn, "keeps the Q16 products in int64");
    t << "\n/* ---- Safety limits "
         "---------------------------------------------------------------------- */\n";
    t.define("HAND_MAX_FINGERTIP_FORCE_MN", max_tip_mn);
    t.define("HAND_MAX_TENDON_TENSION_MN", max_tension_mn);
    t.assert_(
        "0 < HAND_THUMB_FORCE_SETPOINT_MN && HAND_THUMB_FORCE_SETPOINT_MN < "
        "HAND_MAX_FINGERTIP_FORCE_MN && HAND_MAX_FINGERTIP_FORCE_MN < HAND_THUMB_ERROR_LIMIT_MN",
        "0 < setpoint < max fingertip force < error limit");
    t.assert_("HAND_THUMB_OUTPUT_CLAMP_MDEG > 0 && HAND_THUMB_LOOP_PERIOD_US > 0",
              "positive clamp and loop period");
    t.assert_("HAND_THUMB_KP_MDEG_PER_MN_Q16 >= 0 && HAND_THUMB_KD_PER_STEP_MDEG_PER_MN_Q16 >= 0",
              "non-negative gains");
    t << R"(
typedef struct hand_thumb_pd_state {
  int32_t prev_error_mn;
  int32_t primed; /* 0 until the first step: no derivative kick on start-up */
} hand_thumb_pd_state;

static inline void hand_thumb_pd_init(hand_thumb_pd_state* s) {
  s->prev_error_mn = 0;
  s->primed = 0;
}

/* One PD step on a thumb force reading (mN, as hand_adc_to_force_mn returns it). Returns the
 * thumb winding increment in mdeg. A saturated reading counts as a huge force (the controller
 * backs off at the clamp); an invalid one returns 0 and leaves the state untouched. Integer
 * operations only. */
static inline int32_t hand_thumb_pd_step(hand_thumb_pd_state* s, int32_t force_mn) {
  int64_t e, u;
  if (force_mn == HAND_FORCE_INVALID_SENSOR_MN) return 0;
  e = (int64_t)HAND_THUMB_FORCE_SETPOINT_MN - (int64_t)force_mn;
  if (e > HAND_THUMB_ERROR_LIMIT_MN) e = HAND_THUMB_ERROR_LIMIT_MN;
  if (e < -HAND_THUMB_ERROR_LIMIT_MN) e = -HAND_THUMB_ERROR_LIMIT_MN;
  u = hand_q16_mul(HAND_THUMB_KP_MDEG_PER_MN_Q16, e);
  if (s->primed)
    u += hand_q16_mul(HAND_THUMB_KD_PER_STEP_MDEG_PER_MN_Q16, e - (int64_t)s->prev_error_mn);
  s->prev_error_mn = (int32_t)e;
  s->primed = 1;
  if (u > HAND_THUMB_OUTPUT_CLAMP_MDEG) u = HAND_THUMB_OUTPUT_CLAMP_MDEG;
  if (u < -HAND_THUMB_OUTPUT_CLAMP_MDEG) u = -HAND_THUMB_OUTPUT_CLAMP_MDEG;
  return (int32_t)u;
}

)";
  } else {
    t << "/* ---- Thumb force control "
         "----------------------------------------------------------------\n"
         " * This hand has no finger named thumb, so no finger is force-controlled. */\n";
    t.define("HAND_THUMB_FORCE_CONTROL_AVAILABLE", 0,
             "1: the thumb's PD below; 0: the hand has no thumb");
    t << "\n/* ---- Safety limits "
         "---------------------------------------------------------------------- */\n";
    t.define("HAND_MAX_FINGERTIP_FORCE_MN", max_tip_mn);
    t.define("HAND_MAX_TENDON_TENSION_MN", max_tension_mn);
    t.assert_("0 < HAND_MAX_FINGERTIP_FORCE_MN && HAND_MAX_TENDON_TENSION_MN > 0",
              "positive safety limits");
  }
  t << R"(/* 1 when a fingertip reading is saturated or at/above the fingertip force limit. */
static inline int hand_force_over_limit(int32_t force_mn) {
  return force_mn >= HAND_MAX_FINGERTIP_FORCE_MN;
}

)";

  // ---- palm
  t << "/* ---- Palm fold table "
       "-----------------------------------------------------------------------\n";
  if (palm) {
    const PalmOut& p = *palm;
    const size_t nf = hand.palm.frames.size();
    t << " * Quasi-static equilibrium of the palm (springs against the two palm tendons, stops):\n"
         " * row r at palm-servo pulse HAND_PALM_ROW_rr_PULSE_US holds every frame's abduction\n"
         " * (mdeg, from the adducted pose) and the tendon release (um). Row 0: tendons fully "
         "wound\n"
         " * (palm adducted); the last row: the full release. Between rows: linear in the pulse. "
         "*/\n";
    t.define("HAND_PALM_FOLDS", 1, "0: a fixed palm (no palm servo)");
    t.define("HAND_PALM_AVAILABLE", 1);
    t.define_raw("HAND_PALM_SERVO", "HAND_SERVO_" + servos[p.servo].id);
    t.define("HAND_PALM_FRAME_COUNT", static_cast<long long>(nf));
    for (size_t f = 0; f < nf; ++f)
      t.define("HAND_PALM_FRAME_" + p.frame_ids[f], static_cast<long long>(f),
               "\"" + comment_safe(hand.palm.frames[f].name) + "\"");
    const size_t nr = p.pulse_us.size();
    t.define("HAND_PALM_ROWS", static_cast<long long>(nr));
    std::vector<std::string> pm;
    for (size_t r = 0; r < nr; ++r) {
      const std::string m = "HAND_PALM_ROW_" + pad2(static_cast<int>(r)) + "_PULSE_US";
      t.define(m, p.pulse_us[r]);
      pm.push_back(m);
    }
    t.array("int32_t", "hand_palm_pulse_us", pm, "HAND_PALM_ROWS");
    t.array("int32_t", "hand_palm_release_um", strs(p.release_um), "HAND_PALM_ROWS");
    t << "/* hand_palm_frame_angle_mdeg[row * HAND_PALM_FRAME_COUNT + frame] */\n";
    t << "static const int32_t hand_palm_frame_angle_mdeg[] = {\n";
    for (size_t r = 0; r < nr; ++r) {
      t << "  ";
      for (size_t f = 0; f < nf; ++f)
        t << (f ? ", " : "") << static_cast<long long>(p.angle_mdeg[r * nf + f]);
      t << (r + 1 < nr ? ",\n" : "\n");
    }
    t << "};\n";
    t.assert_(
        "sizeof(hand_palm_frame_angle_mdeg) / sizeof(hand_palm_frame_angle_mdeg[0]) == "
        "HAND_PALM_ROWS * HAND_PALM_FRAME_COUNT",
        "palm table has ROWS x FRAME_COUNT angles");
    const std::string op = servos[p.servo].direction > 0 ? " > " : " < ";
    for (size_t r = 0; r + 1 < nr; ++r)
      t.assert_(pm[r] + op + pm[r + 1], "palm pulses strictly monotone, row " + std::to_string(r));
    t << R"(
/* Abduction (mdeg) of palm frame `frame` at palm-servo pulse `pulse_us` (clamped to the table);
 * 0 for an unknown frame. */
static inline int32_t hand_palm_frame_angle_at_pulse_mdeg(uint8_t frame, int32_t pulse_us) {
  int32_t r;
  const int32_t s = hand_palm_pulse_us[HAND_PALM_ROWS - 1] > hand_palm_pulse_us[0] ? 1 : -1;
  const int32_t first = hand_palm_pulse_us[0], last = hand_palm_pulse_us[HAND_PALM_ROWS - 1];
  if (frame >= HAND_PALM_FRAME_COUNT) return 0;
  /* Ends first, so the differences below stay small whatever the argument. */
  if (s > 0 ? pulse_us <= first : pulse_us >= first) return hand_palm_frame_angle_mdeg[frame];
  if (s > 0 ? pulse_us >= last : pulse_us <= last)
    return hand_palm_frame_angle_mdeg[(HAND_PALM_ROWS - 1) * HAND_PALM_FRAME_COUNT + frame];
  for (r = 0; r + 1 < HAND_PALM_ROWS; ++r) {
    const int32_t p0 = hand_palm_pulse_us[r], p1 = hand_palm_pulse_us[r + 1];
    if ((pulse_us - p1) * s <= 0) {
      const int32_t a0 = hand_palm_frame_angle_mdeg[r * HAND_PALM_FRAME_COUNT + frame];
      const int32_t a1 = hand_palm_frame_angle_mdeg[(r + 1) * HAND_PALM_FRAME_COUNT + frame];
      return a0 + (int32_t)(((int64_t)(a1 - a0) * (pulse_us - p0)) / (p1 - p0));
    }
  }
  return hand_palm_frame_angle_mdeg[(HAND_PALM_ROWS - 1) * HAND_PALM_FRAME_COUNT + frame];
}

/* Palm-servo pulse (us) at which frame `frame` reaches `angle_mdeg` along the table (the first
 * row segment that brackets it; clamped to the table's ends). 0 for an unknown frame. */
static inline int32_t hand_palm_pulse_for_frame_angle_us(uint8_t frame, int32_t angle_mdeg) {
  int32_t r;
  if (frame >= HAND_PALM_FRAME_COUNT) return 0;
  if (angle_mdeg <= hand_palm_frame_angle_mdeg[frame]) return hand_palm_pulse_us[0];
  for (r = 0; r + 1 < HAND_PALM_ROWS; ++r) {
    const int32_t a0 = hand_palm_frame_angle_mdeg[r * HAND_PALM_FRAME_COUNT + frame];
    const int32_t a1 = hand_palm_frame_angle_mdeg[(r + 1) * HAND_PALM_FRAME_COUNT + frame];
    if (angle_mdeg <= a1 && a1 > a0) {
      const int32_t p0 = hand_palm_pulse_us[r], p1 = hand_palm_pulse_us[r + 1];
      return p0 + (int32_t)(((int64_t)(p1 - p0) * (angle_mdeg - a0)) / (a1 - a0));
    }
  }
  return hand_palm_pulse_us[HAND_PALM_ROWS - 1];
}
)";
  } else {
    const std::string why = !palm_refusal.empty()  ? palm_refusal
                            : in.palm_note.empty() ? "no palm table was given"
                                                   : in.palm_note;
    t << " * NOT INCLUDED: " << comment_safe(why) << "\n */\n";
    t.define("HAND_PALM_FOLDS", palm_refusal.empty() ? 1 : 0, "0: a fixed palm (no palm servo)");
    t.define("HAND_PALM_AVAILABLE", 0);
  }
  t << "\n#endif /* HAND_PARAMS_H */\n";
  g.text = t.str();
  return g;
}

std::string GeneratedHeader::summary_json(const std::string& out_path) const {
  nlohmann::ordered_json j;
  j["tool_version"] = kVersion;
  j["schema_version"] = kHeaderSchemaVersion;
  j["out"] = out_path;
  j["source_hash"] = source_hash;
  j["bytes"] = text.size();
  j["palm_table"] = has_palm;
  nlohmann::ordered_json sensors = nlohmann::ordered_json::array();
  for (size_t i = 0; i < force_tables.size(); ++i) {
    const ForceTable& t = force_tables[i];
    nlohmann::ordered_json s;
    s["sensor"] = sensor_names[i];
    s["identifier"] = "HAND_SENSOR_" + c_identifier_without_kind(sensor_names[i], "SENSOR");
    s["points"] = t.points;
    s["shift"] = t.shift;
    s["adc_min"] = t.adc_min;
    s["adc_max"] = t.adc_max;
    s["adc_saturation"] = t.adc_saturation;
    s["nodes"] = t.least_squares ? "least_squares" : "sampled";
    s["max_error_n"] = t.max_error_n;
    s["max_error_percent_fs"] = t.max_error_percent_fs;
    s["worst_code"] = t.worst_code;
    sensors.push_back(s);
  }
  j["sensors"] = sensors;
  return j.dump(2) + "\n";
}

}  // namespace foldhand::firmware
