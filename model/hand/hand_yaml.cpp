// The hand description file. Reading is strict: every mapping is checked for unknown and duplicate
// keys, every value for its type and finiteness, and the assembled Hand for consistency
// (validate_hand); each error carries the YAML line and the dotted key path. Writing is canonical:
// fixed key order, every value present, numbers in the shortest form that parses back to the same
// SI double (see file_value), so reading and writing are exact inverses on written files.
#include "model/hand/hand_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string_view>

#include "model/hand/spring_rate.hpp"
#include "model/io/atomic_file.hpp"
#include "model/io/input_error.hpp"
#include "model/io/sha256.hpp"
#include "model/io/utf8.hpp"
#include "model/io/yaml_map.hpp"
#include "model/kinematics/finger_chain.hpp"

namespace foldhand::model {
namespace {

using Json = nlohmann::ordered_json;

// ---------------------------------------------------------------------------------------------
// Units: the file value times `to_si` is the SI value. The factors are the ones default_hand()
// multiplies by, so the default's values are reproduced exactly.
struct Unit {
  double to_si;
  const char* name;  // for messages
};
constexpr Unit kMm{1e-3, "mm"};
constexpr Unit kDeg{M_PI / 180.0, "deg"};
constexpr Unit kNmmPerRad{1e-3, "N·mm/rad"};
constexpr Unit kNPerMm{1e3, "N/mm"};
constexpr Unit kNmm{1e-3, "N·mm"};
constexpr Unit kMs{1e-3, "ms"};
constexpr Unit kUs{1.0, "µs"};
constexpr Unit kN{1.0, "N"};
constexpr Unit kV{1.0, "V"};
constexpr Unit kOhm{1.0, "Ω"};
constexpr Unit kDegPerN{1.0, "deg/N"};
constexpr Unit kDegSPerN{1.0, "deg·s/N"};
constexpr Unit kPlainDeg{1.0, "deg"};  // Control stores degrees as degrees
constexpr Unit kNone{1.0, ""};

std::string unit_suffix(const Unit& u) {
  return u.name[0] ? std::string(" ") + u.name : "";
}

// Shortest round-trip text of a double, fixed notation unless that is much longer.
std::string format_number(double x) {
  if (x == 0) return "0";  // also folds −0
  char buf[512];
  auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::fixed);
  std::string fixed = r.ec == std::errc() ? std::string(buf, r.ptr) : std::string();
  r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::scientific);
  std::string sci(buf, r.ptr);
  if (!fixed.empty() && fixed.size() <= sci.size() + 4 && fixed.size() <= 24) return fixed;
  return sci;
}

// ---------------------------------------------------------------------------------------------
// Plausibility bounds, in the FILE's unit of each key (the table in hand-file.md, "Plausibility
// bounds", lists the same numbers; a test reads that table and checks every row against this
// code). They are generous for any hand a designer could build and refuse nonsense such as a
// 1e308 mm phalanx, which is finite but overflows inertia and hull computations downstream.
// Keys are dotted paths with list indices removed ("fingers[].phalanges[].length_mm").
struct Bound {
  double lo, hi;
  bool either_sign = false;  // |x| in [lo, hi], for a value whose sign carries meaning (v_ref)
  bool admits(double x) const {
    if (!std::isfinite(x)) return false;
    const double a = either_sign ? std::fabs(x) : x;
    return a >= lo && a <= hi;
  }
  std::string expected(const Unit& u) const {
    const std::string range = format_number(lo) + "…" + format_number(hi) + unit_suffix(u);
    return either_sign ? "expected ±" + range + " (either sign, not 0)" : "expected " + range;
  }
};

const std::map<std::string, Bound>& bounds() {
  static const std::map<std::string, Bound> table = [] {
    std::map<std::string, Bound> t = {
        {"palm.hole_radius_l1_mm", {0.5, 500}},
        {"palm.layer_offset_d_mm", {0.1, 100}},
        {"palm.plate_thickness_b_mm", {0, 100}},
        {"palm.pulley_radius_mm", {0.5, 200}},
        {"palm.frames[].abduction_min_deg", {-180, 180}},
        {"palm.frames[].abduction_max_deg", {-180, 180}},
        {"palm.frames[].hole_angle_deg", {-180, 180}},
        {"fingers[].mount.position_mm[]", {-1000, 1000}},
        {"fingers[].mount.rpy_deg[]", {-360, 360}},
        {"fingers[].base.axis[]", {-1e6, 1e6}},
        {"fingers[].base.min_deg", {-180, 180}},
        {"fingers[].base.max_deg", {-180, 180}},
        {"fingers[].tendon_pulley_radius_mm", {0.5, 200}},
        {"fingers[].phalanges[].length_mm", {1, 500}},
        {"fingers[].phalanges[].thickness_mm", {0.5, 200}},
        {"fingers[].phalanges[].width_mm", {0.5, 200}},
        {"fingers[].phalanges[].joint_min_deg", {-180, 180}},
        {"fingers[].phalanges[].joint_max_deg", {-180, 180}},
        {"fingers[].phalanges[].contact_at", {0, 1}},
        {"fingers[].phalanges[].tendon_moment_arm_mm", {0.1, 100}},
        {"fingers[].phalanges[].dorsal_spring.anchor_proximal_mm", {0.1, 500}},
        {"fingers[].phalanges[].dorsal_spring.anchor_distal_mm", {0.1, 500}},
        {"fingers[].phalanges[].dorsal_spring.bearing_radius_mm", {0.05, 100}},
        {"fingers[].phalanges[].dorsal_spring.alpha0_deg", {0.01, 180}},
        {"fingers[].phalanges[].dorsal_spring.rate_n_per_mm", {1e-5, 10000}},
        {"fingers[].phalanges[].dorsal_spring.free_length_mm", {0.1, 1000}},
        {"servos[].pulse_min_us", {10, 100000}},
        {"servos[].pulse_neutral_us", {10, 100000}},
        {"servos[].pulse_max_us", {10, 100000}},
        {"servos[].period_us", {1000, 100000}},
        {"servos[].travel_deg", {0.1, 360}},
        {"servos[].stall_torque_nmm", {0.1, 1e6}},
        {"sensors[].full_scale_n", {0.01, 100000}},
        {"sensors[].front_end.v_ref_v", {0.01, 50, true}},
        {"sensors[].front_end.feedback_resistance_ohm", {1, 1e9}},
        {"sensors[].front_end.adc_reference_v", {0.1, 50}},
        {"contact.friction_mu", {0.001, 10}},
        {"control.thumb_force_setpoint_n", {0, 10000}},
        {"control.kp_deg_per_n", {0, 10000}},
        {"control.kd_deg_s_per_n", {0, 10000}},
        {"control.loop_period_ms", {0.01, 10000}},
        {"control.output_clamp_deg", {0.001, 360}},
        {"control.max_fingertip_force_n", {0.01, 10000}},
        {"control.max_tendon_tension_n", {0.01, 100000}},
        {"envelope.length_mm", {1, 5000}},
        {"envelope.width_mm", {1, 5000}},
        {"envelope.thickness_mm", {1, 5000}},
    };
    // Torsion springs: the same bounds wherever one appears.
    for (const char* at : {"palm.springs[].spring.", "fingers[].base.spring."}) {
      const std::string p = at;
      t[p + "rate_nmm_per_rad"] = {1e-3, 1e6};
      t[p + "wire_diameter_mm"] = {0.05, 20};
      t[p + "outer_diameter_mm"] = {0.2, 300};
      t[p + "total_coils"] = {0.25, 1000};
      t[p + "free_leg_angle_deg"] = {0, 360};
      t[p + "unloaded_angle_deg"] = {-360, 360};
    }
    return t;
  }();
  return table;
}

// "fingers[2].phalanges[0].length_mm" -> "fingers[].phalanges[].length_mm".
std::string key_pattern(const std::string& path) {
  std::string out;
  for (size_t i = 0; i < path.size(); ++i) {
    out += path[i];
    if (path[i] == '[') {
      while (i + 1 < path.size() && path[i + 1] != ']') ++i;
    }
  }
  return out;
}

const Bound* bound_of(const std::string& path) {
  const auto& t = bounds();
  auto it = t.find(key_pattern(path));
  return it == t.end() ? nullptr : &it->second;
}

// Integer keys and list sizes (documented beside the number bounds).
constexpr int kMaxLayer = 64;       // |layer|
constexpr size_t kMaxFingers = 16;  // fingers[]
// fingers[].phalanges[]: as many as a FingerChain holds (its fixed-size joint arrays), so a hand
// that validates is one every command can evaluate.
constexpr size_t kMaxPhalangesPerFinger = static_cast<size_t>(model::kMaxPhalanges);
constexpr size_t kMaxTextBytes = 256;  // every string

// The file value to write for SI value v. Among doubles f near v/to_si, take those whose f·to_si
// is the nearest achievable SI value t to v, and of those the one with the shortest text (ties:
// the smaller). Reading it back gives exactly t, and t maps to the same text again, so the
// canonical file is a fixed point of write∘read; t = v whenever v is reachable from a file value
// (always for values that came from a file or from default_hand()).
double file_value(double v, const Unit& u) {
  if (u.to_si == 1.0 || !std::isfinite(v) || v == 0) return v;
  const double f0 = v / u.to_si;
  double best_f = f0, best_t = f0 * u.to_si, best_d = std::fabs(best_t - v);
  double lo = f0, hi = f0;
  for (int i = 0; i < 8; ++i) {
    lo = std::nextafter(lo, -INFINITY);
    hi = std::nextafter(hi, INFINITY);
    for (double c : {lo, hi}) {
      const double t = c * u.to_si, d = std::fabs(t - v);
      if (d < best_d || (d == best_d && t < best_t)) best_f = c, best_t = t, best_d = d;
    }
  }
  double a = best_f, b = best_f;
  for (int i = 0; i < 64 && std::nextafter(a, -INFINITY) * u.to_si == best_t; ++i)
    a = std::nextafter(a, -INFINITY);
  for (int i = 0; i < 64 && std::nextafter(b, INFINITY) * u.to_si == best_t; ++i)
    b = std::nextafter(b, INFINITY);
  double pick = a;
  size_t len = format_number(a).size();
  for (double c = std::nextafter(a, INFINITY); c <= b; c = std::nextafter(c, INFINITY)) {
    const size_t l = format_number(c).size();
    if (l < len) pick = c, len = l;
  }
  return pick;
}

// ---------------------------------------------------------------------------------------------
// Schema key lists (also the candidates for "did you mean").
const std::vector<std::string> kTopKeys = {"schema_version", "name",    "palm",
                                           "fingers",        "servos",  "sensors",
                                           "contact",        "control", "envelope"};
const std::vector<std::string> kPalmKeys = {"hole_radius_l1_mm",
                                            "layer_offset_d_mm",
                                            "plate_thickness_b_mm",
                                            "pulley_radius_mm",
                                            "servo",
                                            "frames",
                                            "springs",
                                            "tendons"};
const std::vector<std::string> kFrameKeys = {
    "name", "side", "layer", "abduction_min_deg", "abduction_max_deg", "hole_angle_deg"};
const std::vector<std::string> kPalmSpringKeys = {"inner", "outer", "spring"};
const std::vector<std::string> kTendonKeys = {"name", "route"};
const std::vector<std::string> kTorsionKeys = {
    "rate_nmm_per_rad",   "wire_diameter_mm", "outer_diameter_mm", "total_coils",
    "free_leg_angle_deg", "material",         "unloaded_angle_deg"};
const std::vector<std::string> kFingerKeys = {
    "name", "frame", "mount", "base", "tendon_pulley_radius_mm", "servo", "sensor", "phalanges"};
const std::vector<std::string> kMountKeys = {"position_mm", "rpy_deg"};
const std::vector<std::string> kBaseKeys = {"axis", "min_deg", "max_deg", "spring"};
const std::vector<std::string> kPhalanxKeys = {
    "length_mm",  "thickness_mm",         "width_mm",     "joint_min_deg", "joint_max_deg",
    "contact_at", "tendon_moment_arm_mm", "dorsal_spring"};
const std::vector<std::string> kDorsalKeys = {"anchor_proximal_mm", "anchor_distal_mm",
                                              "bearing_radius_mm",  "alpha0_deg",
                                              "rate_n_per_mm",      "free_length_mm"};
const std::vector<std::string> kServoKeys = {
    "name",         "model",     "channel",    "pulse_min_us", "pulse_neutral_us",
    "pulse_max_us", "period_us", "travel_deg", "direction",    "stall_torque_nmm"};
const std::vector<std::string> kSensorKeys = {"name", "finger", "model", "full_scale_n",
                                              "front_end"};
const std::vector<std::string> kFrontEndKeys = {"v_ref_v", "feedback_resistance_ohm", "adc_bits",
                                                "adc_reference_v"};
const std::vector<std::string> kContactKeys = {"friction_mu"};
const std::vector<std::string> kControlKeys = {
    "thumb_force_setpoint_n", "kp_deg_per_n",          "kd_deg_s_per_n",      "loop_period_ms",
    "output_clamp_deg",       "max_fingertip_force_n", "max_tendon_tension_n"};
const std::vector<std::string> kEnvelopeKeys = {"length_mm", "width_mm", "thickness_mm"};
const std::vector<std::string> kMaterials = {"music_wire", "stainless_302"};

using io::edit_distance;
using io::join_list;
using io::nearest;

std::string child(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
std::string elem(const std::string& path, size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

// ---------------------------------------------------------------------------------------------
// Reading.
using LineMap = std::map<std::string, int>;

int line_of(const YAML::Node& n) {
  return io::yaml_line(n);
}

// User text echoed in a message: invalid UTF-8 and control bytes shown as \xNN.
std::string shown(const std::string& s) {
  return io::utf8_printable(s);
}

std::string kind_of(const YAML::Node& n) {
  return io::yaml_kind(n);
}

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(int line, const std::string& key, const std::string& msg) const {
    throw InputError(file_, line, key, msg);
  }
  const std::string& file() const { return file_; }
  LineMap lines;

 private:
  std::string file_;
};

// A mapping of the hand file: io::YamlMap (unknown, duplicate and ill-typed keys refused) plus
// the hand's units and plausibility bounds, and every key's line recorded for the validator.
class MapView {
 public:
  MapView(Reader& r, const YAML::Node& n, std::string path, const std::vector<std::string>& keys,
          int line_hint = 0)
      : r_(r), map_(n, r.file(), std::move(path), keys, line_hint) {
    for (const auto& e : map_.entries()) r.lines[map_.key(e.key)] = e.line;
  }

  const std::string& path() const { return map_.path(); }
  int line() const { return map_.line(); }
  bool has(const std::string& key) const { return map_.has(key); }
  int line_of_key(const std::string& key) const { return map_.line_of(key); }
  const YAML::Node& need(const std::string& key, const std::string& expected) const {
    return map_.need(key, expected);
  }

  double number(const std::string& key, const Unit& u) const {
    const std::string what = "a number" + (u.name[0] ? std::string(" in ") + u.name : "");
    return to_number(need(key, what), child(path(), key), line_of_key(key), u);
  }
  double number_or(const std::string& key, const Unit& u, double default_si) const {
    return has(key) ? number(key, u) : default_si;
  }
  int integer(const std::string& key) const { return map_.integer(key); }
  int integer_or(const std::string& key, int def) const { return map_.integer_or(key, def); }
  std::string string(const std::string& key) const { return map_.string(key); }
  std::string string_or(const std::string& key, const std::string& def) const {
    return map_.string_or(key, def);
  }
  const YAML::Node& sequence(const std::string& key, const std::string& of) const {
    return map_.sequence(key, of);
  }
  Eigen::Vector3d vector3(const std::string& key, const Unit& u) const {
    const std::string p = child(path(), key);
    const std::string what =
        "a list of 3 numbers" + (u.name[0] ? " in " + std::string(u.name) : "");
    const YAML::Node& n = need(key, what);
    if (!n.IsSequence() || n.size() != 3)
      r_.fail(line_of_key(key), p,
              "expected " + what + " [x, y, z], got " +
                  (n.IsSequence() ? std::to_string(n.size()) + " entries" : kind_of(n)));
    Eigen::Vector3d v;
    for (size_t i = 0; i < 3; ++i) {
      const int l = line_of(n[i]) > 0 ? line_of(n[i]) : line_of_key(key);
      r_.lines[elem(p, i)] = l;
      v[static_cast<int>(i)] = to_number(n[i], elem(p, i), l, u);
    }
    return v;
  }

  // A number in the key's file unit, checked against its plausibility bound before any
  // conversion can overflow or hide it, returned in SI.
  double to_number(const YAML::Node& n, const std::string& p, int line, const Unit& u) const {
    const double x = io::yaml_number(n, r_.file(), line, p, u.name);
    if (const Bound* b = bound_of(p)) {
      if (!b->admits(x)) r_.fail(line, p, b->expected(u) + ", got " + format_number(x));
    }
    const double si = x * u.to_si;
    if (!std::isfinite(si))
      r_.fail(line, p,
              "'" + n.Scalar() + "' " + unit_suffix(u) + " is out of the double range in SI");
    return si;
  }
  std::string to_string(const YAML::Node& n, const std::string& p, int line) const {
    return io::yaml_string(n, r_.file(), line, p);
  }

  Reader& reader() const { return r_; }

 private:
  Reader& r_;
  io::YamlMap map_;
};

// Elements of a sequence, each with its path and line recorded.
template <typename F>
void for_each_elem(const MapView& m, const std::string& key, const std::string& of, F&& f) {
  const YAML::Node& seq = m.sequence(key, of);
  const std::string p = child(m.path(), key);
  for (size_t i = 0; i < seq.size(); ++i) {
    const int l = line_of(seq[i]) > 0 ? line_of(seq[i]) : m.line_of_key(key);
    m.reader().lines[elem(p, i)] = l;
    f(seq[i], elem(p, i), l);
  }
}

TorsionSpring read_torsion(Reader& r, const YAML::Node& n, const std::string& path, int hint) {
  MapView m(r, n, path, kTorsionKeys, hint);
  TorsionSpring s;
  s.unloaded_angle_rad = m.number("unloaded_angle_deg", kDeg);
  const bool any_geometry = m.has("wire_diameter_mm") || m.has("outer_diameter_mm") ||
                            m.has("total_coils") || m.has("free_leg_angle_deg") ||
                            m.has("material");
  if (!any_geometry && !m.has("rate_nmm_per_rad"))
    r.fail(m.line(), path,
           "give the spring either by rate (rate_nmm_per_rad) or by wire geometry "
           "(wire_diameter_mm, outer_diameter_mm, total_coils, free_leg_angle_deg, material)");
  if (any_geometry) {
    TorsionSpringGeometry g;
    g.wire_diameter_m = m.number("wire_diameter_mm", kMm);
    g.outer_diameter_m = m.number("outer_diameter_mm", kMm);
    g.total_coils = m.number("total_coils", kNone);
    g.free_leg_angle_rad = m.number("free_leg_angle_deg", kDeg);
    const std::string mat = m.string_or("material", "music_wire");
    if (mat == "music_wire")
      g.material = WireMaterial::kMusicWire;
    else if (mat == "stainless_302")
      g.material = WireMaterial::kStainless302;
    else
      r.fail(m.line_of_key("material"), child(path, "material"),
             "unknown wire material '" + shown(mat) + "'; did you mean '" +
                 nearest(mat, kMaterials) + "'? (one of: " + join_list(kMaterials) + ")");
    s.geometry = g;
    s.rate_nm_per_rad = torsion_rate_nm_per_rad(g);
    const bool geometry_sane =
        g.wire_diameter_m > 0 && g.outer_diameter_m > 2 * g.wire_diameter_m && g.total_coils > 0;
    if (m.has("rate_nmm_per_rad") && geometry_sane) {
      const double given = m.number("rate_nmm_per_rad", kNmmPerRad);
      const double rel = std::fabs(given - s.rate_nm_per_rad) / s.rate_nm_per_rad;
      if (!(rel <= 0.01)) {
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "given rate %.6g N·mm/rad disagrees with the rate from the wire geometry, "
                      "%.6g N·mm/rad, by %.3g %% (more than 1 %%); give one or the other",
                      given * 1e3, s.rate_nm_per_rad * 1e3, rel * 100);
        r.fail(m.line_of_key("rate_nmm_per_rad"), child(path, "rate_nmm_per_rad"), buf);
      }
    }
  } else {
    s.rate_nm_per_rad = m.number("rate_nmm_per_rad", kNmmPerRad);
  }
  return s;
}

DorsalSpring read_dorsal(Reader& r, const YAML::Node& n, const std::string& path, int hint) {
  MapView m(r, n, path, kDorsalKeys, hint);
  DorsalSpring d;
  d.anchor_proximal_m = m.number("anchor_proximal_mm", kMm);
  d.anchor_distal_m = m.number("anchor_distal_mm", kMm);
  d.bearing_radius_m = m.number("bearing_radius_mm", kMm);
  d.alpha0_rad = m.number("alpha0_deg", kDeg);
  d.rate_n_per_m = m.number("rate_n_per_mm", kNPerMm);
  d.free_length_m = m.number("free_length_mm", kMm);
  return d;
}

Phalanx read_phalanx(Reader& r, const YAML::Node& n, const std::string& path, int hint) {
  MapView m(r, n, path, kPhalanxKeys, hint);
  Phalanx p;
  p.length_m = m.number("length_mm", kMm);
  p.thickness_m = m.number("thickness_mm", kMm);
  p.width_m = m.number("width_mm", kMm);
  p.joint_min_rad = m.number_or("joint_min_deg", kDeg, 0.0);
  p.joint_max_rad = m.number("joint_max_deg", kDeg);
  p.contact_at = m.number_or("contact_at", kNone, 0.5);
  p.tendon_moment_arm_m = m.number("tendon_moment_arm_mm", kMm);
  p.dorsal = read_dorsal(r, m.need("dorsal_spring", "a mapping"), child(path, "dorsal_spring"),
                         m.line_of_key("dorsal_spring"));
  return p;
}

Finger read_finger(Reader& r, const YAML::Node& n, const std::string& path, int hint) {
  MapView m(r, n, path, kFingerKeys, hint);
  Finger f;
  f.name = m.string("name");
  f.frame = m.string("frame");
  {
    const std::string mp = child(path, "mount");
    MapView mount(r, m.need("mount", "a mapping"), mp, kMountKeys, m.line_of_key("mount"));
    f.mount.position_m = mount.vector3("position_mm", kMm);
    f.mount.rpy_rad = mount.vector3("rpy_deg", kDeg);
  }
  {
    const std::string bp = child(path, "base");
    MapView base(r, m.need("base", "a mapping"), bp, kBaseKeys, m.line_of_key("base"));
    Eigen::Vector3d axis = base.vector3("axis", kNone);
    const double norm = axis.norm();
    if (!(norm > 1e-9))
      r.fail(base.line_of_key("axis"), child(bp, "axis"),
             "the compliant base axis must be a nonzero vector (it is normalised on input)");
    // Normalise only what is not already unit, so a written unit axis reads back bit for bit.
    if (std::fabs(norm - 1.0) > 1e-12) axis /= norm;
    f.base.axis = axis;
    f.base.min_rad = base.number("min_deg", kDeg);
    f.base.max_rad = base.number("max_deg", kDeg);
    f.base.spring = read_torsion(r, base.need("spring", "a mapping"), child(bp, "spring"),
                                 base.line_of_key("spring"));
  }
  f.tendon_pulley_radius_m = m.number("tendon_pulley_radius_mm", kMm);
  f.servo = m.string("servo");
  f.sensor = m.string_or("sensor", "");
  for_each_elem(m, "phalanges", "phalanx mappings",
                [&](const YAML::Node& e, const std::string& p, int l) {
                  f.phalanges.push_back(read_phalanx(r, e, p, l));
                });
  return f;
}

Palm read_palm(Reader& r, const YAML::Node& n, const std::string& path, int hint) {
  MapView m(r, n, path, kPalmKeys, hint);
  Palm p;
  p.servo = m.string_or("servo", "");
  for_each_elem(m, "frames", "frame mappings",
                [&](const YAML::Node& e, const std::string& ep, int l) {
                  MapView f(r, e, ep, kFrameKeys, l);
                  PalmFrame fr;
                  fr.name = f.string("name");
                  fr.side = f.integer("side");
                  fr.layer = f.integer("layer");
                  fr.abduction_min_rad = f.number_or("abduction_min_deg", kDeg, 0.0);
                  fr.abduction_max_rad = f.number("abduction_max_deg", kDeg);
                  fr.hole_angle_rad = f.number_or("hole_angle_deg", kDeg, 0.0);
                  p.frames.push_back(fr);
                });
  if (m.has("springs"))
    for_each_elem(m, "springs", "spring mappings",
                  [&](const YAML::Node& e, const std::string& ep, int l) {
                    MapView s(r, e, ep, kPalmSpringKeys, l);
                    PalmSpring ps;
                    ps.inner = s.string("inner");
                    ps.outer = s.string("outer");
                    ps.spring = read_torsion(r, s.need("spring", "a mapping"), child(ep, "spring"),
                                             s.line_of_key("spring"));
                    p.springs.push_back(ps);
                  });
  if (m.has("tendons"))
    for_each_elem(m, "tendons", "tendon mappings",
                  [&](const YAML::Node& e, const std::string& ep, int l) {
                    MapView t(r, e, ep, kTendonKeys, l);
                    PalmTendon pt;
                    pt.name = t.string("name");
                    for_each_elem(t, "route", "frame names",
                                  [&](const YAML::Node& fe, const std::string& fp, int fl) {
                                    pt.route.push_back(t.to_string(fe, fp, fl));
                                  });
                    p.tendons.push_back(pt);
                  });
  // A fixed palm (only the side-0 frame) without a palm servo has no fan mechanism: l1, d, b and
  // the pulley then mean nothing and may be left out (0 = not given). Otherwise they are
  // required; a missing palm servo of a moving palm is reported by validate_hand.
  const bool moves =
      std::any_of(p.frames.begin(), p.frames.end(), [](const PalmFrame& f) { return f.side != 0; });
  const bool optional = !moves && p.servo.empty();
  auto dim = [&](const char* key) {
    return optional ? m.number_or(key, kMm, 0.0) : m.number(key, kMm);
  };
  p.hole_radius_l1_m = dim("hole_radius_l1_mm");
  p.layer_offset_d_m = dim("layer_offset_d_mm");
  p.plate_thickness_b_m = dim("plate_thickness_b_mm");
  p.pulley_radius_m = dim("pulley_radius_mm");
  return p;
}

Hand read_hand(Reader& r, const YAML::Node& root) {
  MapView m(r, root, "", kTopKeys, 1);
  if (m.has("schema_version")) {
    const int v = m.integer("schema_version");
    if (v != 1)
      r.fail(m.line_of_key("schema_version"), "schema_version",
             "this foldhand reads hand files of schema_version 1, got " + std::to_string(v));
  }
  Hand h;
  h.name = m.string("name");
  h.palm = read_palm(r, m.need("palm", "a mapping"), "palm", m.line_of_key("palm"));
  for_each_elem(m, "fingers", "finger mappings",
                [&](const YAML::Node& e, const std::string& p, int l) {
                  h.fingers.push_back(read_finger(r, e, p, l));
                });
  for_each_elem(m, "servos", "servo mappings",
                [&](const YAML::Node& e, const std::string& p, int l) {
                  MapView s(r, e, p, kServoKeys, l);
                  Servo sv;
                  sv.name = s.string("name");
                  sv.model = s.string("model");
                  sv.channel = s.integer("channel");
                  sv.pulse_min_us = s.number("pulse_min_us", kUs);
                  sv.pulse_neutral_us = s.number("pulse_neutral_us", kUs);
                  sv.pulse_max_us = s.number("pulse_max_us", kUs);
                  sv.period_us = s.number_or("period_us", kUs, 20000.0);
                  sv.travel_rad = s.number("travel_deg", kDeg);
                  sv.direction = s.integer_or("direction", 1);
                  sv.stall_torque_nm = s.number("stall_torque_nmm", kNmm);
                  h.servos.push_back(sv);
                });
  if (m.has("sensors"))
    for_each_elem(
        m, "sensors", "sensor mappings", [&](const YAML::Node& e, const std::string& p, int l) {
          MapView s(r, e, p, kSensorKeys, l);
          Sensor sn;
          sn.name = s.string("name");
          sn.finger = s.string("finger");
          sn.model = s.string("model");
          sn.full_scale_n = s.number("full_scale_n", kN);
          MapView fe(r, s.need("front_end", "a mapping"), child(p, "front_end"), kFrontEndKeys,
                     s.line_of_key("front_end"));
          sn.front_end.v_ref_v = fe.number("v_ref_v", kV);
          sn.front_end.feedback_resistance_ohm = fe.number("feedback_resistance_ohm", kOhm);
          sn.front_end.adc_bits = fe.integer("adc_bits");
          sn.front_end.adc_reference_v = fe.number("adc_reference_v", kV);
          h.sensors.push_back(sn);
        });
  {
    MapView c(r, m.need("contact", "a mapping"), "contact", kContactKeys, m.line_of_key("contact"));
    h.contact.friction_mu = c.number("friction_mu", kNone);
  }
  {
    MapView c(r, m.need("control", "a mapping"), "control", kControlKeys, m.line_of_key("control"));
    h.control.thumb_force_setpoint_n = c.number("thumb_force_setpoint_n", kN);
    h.control.kp_deg_per_n = c.number("kp_deg_per_n", kDegPerN);
    h.control.kd_deg_s_per_n = c.number("kd_deg_s_per_n", kDegSPerN);
    h.control.loop_period_s = c.number("loop_period_ms", kMs);
    h.control.output_clamp_deg = c.number("output_clamp_deg", kPlainDeg);
    h.control.max_fingertip_force_n = c.number("max_fingertip_force_n", kN);
    h.control.max_tendon_tension_n = c.number("max_tendon_tension_n", kN);
  }
  {
    MapView e(r, m.need("envelope", "a mapping"), "envelope", kEnvelopeKeys,
              m.line_of_key("envelope"));
    h.envelope.length_m = e.number("length_mm", kMm);
    h.envelope.width_m = e.number("width_mm", kMm);
    h.envelope.thickness_m = e.number("thickness_mm", kMm);
  }
  return h;
}

// ---------------------------------------------------------------------------------------------
// Validation.
class Validator {
 public:
  Validator(const Hand& h, const std::string& file, const LineMap* lines)
      : h_(h), file_(file), lines_(lines) {}

  [[noreturn]] void fail(const std::string& key, const std::string& msg) const {
    throw InputError(file_, line(key), key, msg);
  }
  // The line of a key, or of its nearest recorded ancestor (a defaulted key reports its mapping).
  int line(std::string key) const {
    if (!lines_) return 0;
    while (!key.empty()) {
      auto it = lines_->find(key);
      if (it != lines_->end()) return it->second;
      const size_t cut = key.find_last_of(".[");
      if (cut == std::string::npos) break;
      key.resize(cut);
    }
    return 0;
  }

  static std::string num(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
  }
  // v is SI; messages speak in the file's unit.
  void finite(const std::string& key, double v) const {
    if (!std::isfinite(v)) fail(key, "every number must be finite, got " + num(v));
  }
  // The key's plausibility bound (bounds()), checked on the value in the file's unit. A value
  // read from a file passed the same check in the reader; the slack of 1e-12 only absorbs the
  // rounding of SI → file unit, so that a file's exact bound stays accepted here.
  void bounded(const std::string& key, double v, const Unit& u) const {
    finite(key, v);
    const Bound* b = bound_of(key);
    if (!b) return;
    const double f = v / u.to_si;
    const double a = b->either_sign ? std::fabs(f) : f;
    const double slack = 1e-12 * std::max({std::fabs(b->lo), std::fabs(b->hi), 1e-300});
    const bool ok =
        std::isfinite(f) && a >= b->lo - slack && a <= b->hi + slack && !(b->either_sign && f == 0);
    if (!ok) fail(key, b->expected(u) + ", got " + format_number(file_value(v, u)));
  }
  // A key that a fixed palm without servo may leave out (0 = not given).
  void bounded_or_absent(const std::string& key, double v, const Unit& u, bool optional) const {
    if (optional && v == 0) return;
    bounded(key, v, u);
  }
  void less(const std::string& key_lo, double lo, const std::string& key_hi, double hi,
            const Unit& u, bool strict) const {
    if (strict ? !(lo < hi) : !(lo <= hi))
      fail(key_hi, std::string("must be ") + (strict ? "greater than " : "at least ") + key_lo +
                       " (" + num(lo / u.to_si) + unit_suffix(u) + "), got " + num(hi / u.to_si) +
                       unit_suffix(u));
  }
  // Every string of the file: well-formed UTF-8 (JSON, URDF and MJCF writers need it), no
  // control characters (XML 1.0 cannot carry them), at most kMaxTextBytes bytes.
  void text(const std::string& key, const std::string& s) const {
    io::require_utf8_text(s, file_, line(key), key);
    if (s.size() > kMaxTextBytes)
      fail(key, "must be at most " + std::to_string(kMaxTextBytes) + " bytes long, got " +
                    std::to_string(s.size()));
  }
  void name(const std::string& key, const std::string& n) const {
    if (n.empty()) fail(key, "must not be empty");
  }
  template <typename Vec>
  void unique_names(const std::string& path, const Vec& v, const char* what) const {
    std::map<std::string, size_t> seen;
    for (size_t i = 0; i < v.size(); ++i) {
      name(elem(path, i) + ".name", v[i].name);
      auto [it, fresh] = seen.emplace(v[i].name, i);
      if (!fresh)
        fail(elem(path, i) + ".name", std::string("duplicate ") + what + " name '" + v[i].name +
                                          "' (also " + elem(path, it->second) + ")");
    }
  }
  void reference(const std::string& key, const std::string& value, int index, const char* what,
                 const std::vector<std::string>& names) const {
    if (index >= 0) return;
    std::string msg = std::string("unknown ") + what + " '" + value + "'";
    if (!names.empty()) msg += "; did you mean '" + nearest(value, names) + "'?";
    msg +=
        names.empty() ? std::string(" (none are defined)") : " (defined: " + join_list(names) + ")";
    fail(key, msg);
  }

  void torsion(const std::string& p, const TorsionSpring& s) const {
    bounded(p + ".unloaded_angle_deg", s.unloaded_angle_rad, kDeg);
    if (s.geometry) {
      const auto& g = *s.geometry;
      bounded(p + ".wire_diameter_mm", g.wire_diameter_m, kMm);
      bounded(p + ".outer_diameter_mm", g.outer_diameter_m, kMm);
      if (!(g.outer_diameter_m > 2 * g.wire_diameter_m))
        fail(p + ".outer_diameter_mm",
             "must exceed twice the wire diameter (" + num(2e3 * g.wire_diameter_m) +
                 " mm) so the coil has an inner bore, got " + num(g.outer_diameter_m * 1e3));
      bounded(p + ".total_coils", g.total_coils, kNone);
      bounded(p + ".free_leg_angle_deg", g.free_leg_angle_rad, kDeg);
      if (g.material != WireMaterial::kMusicWire && g.material != WireMaterial::kStainless302)
        fail(p + ".material", "unknown wire material");
      const double k = torsion_rate_nm_per_rad(g);
      if (!(std::fabs(s.rate_nm_per_rad - k) <= 1e-9 * k))
        fail(p, "rate " + num(s.rate_nm_per_rad * 1e3) +
                    " N·mm/rad does not match the rate from its wire geometry, " + num(k * 1e3) +
                    " N·mm/rad");
    }
    if (!s.geometry) {
      bounded(p + ".rate_nmm_per_rad", s.rate_nm_per_rad, kNmmPerRad);
    } else if (const Bound* b = bound_of(p + ".rate_nmm_per_rad");
               b && !b->admits(s.rate_nm_per_rad / kNmmPerRad.to_si)) {
      // The rate is resolved, not written: name the spring and say where the number came from.
      fail(p, "its wire geometry resolves to a rate of " + num(s.rate_nm_per_rad * 1e3) +
                  " N·mm/rad; " + b->expected(kNmmPerRad));
    }
  }

  // Every string first, so that no later message echoes ill-formed text.
  void texts() const {
    const Hand& h = h_;
    text("name", h.name);
    text("palm.servo", h.palm.servo);
    for (size_t i = 0; i < h.palm.frames.size(); ++i)
      text(elem("palm.frames", i) + ".name", h.palm.frames[i].name);
    for (size_t i = 0; i < h.palm.springs.size(); ++i) {
      text(elem("palm.springs", i) + ".inner", h.palm.springs[i].inner);
      text(elem("palm.springs", i) + ".outer", h.palm.springs[i].outer);
    }
    for (size_t i = 0; i < h.palm.tendons.size(); ++i) {
      const std::string p = elem("palm.tendons", i);
      text(p + ".name", h.palm.tendons[i].name);
      for (size_t j = 0; j < h.palm.tendons[i].route.size(); ++j)
        text(elem(p + ".route", j), h.palm.tendons[i].route[j]);
    }
    for (size_t i = 0; i < h.fingers.size(); ++i) {
      const std::string p = elem("fingers", i);
      text(p + ".name", h.fingers[i].name);
      text(p + ".frame", h.fingers[i].frame);
      text(p + ".servo", h.fingers[i].servo);
      text(p + ".sensor", h.fingers[i].sensor);
    }
    for (size_t i = 0; i < h.servos.size(); ++i) {
      text(elem("servos", i) + ".name", h.servos[i].name);
      text(elem("servos", i) + ".model", h.servos[i].model);
    }
    for (size_t i = 0; i < h.sensors.size(); ++i) {
      text(elem("sensors", i) + ".name", h.sensors[i].name);
      text(elem("sensors", i) + ".finger", h.sensors[i].finger);
      text(elem("sensors", i) + ".model", h.sensors[i].model);
    }
  }

  void run() const {
    const Hand& h = h_;
    texts();
    name("name", h.name);
    std::vector<std::string> frame_names, finger_names, servo_names, sensor_names;
    for (const auto& f : h.palm.frames) frame_names.push_back(f.name);
    for (const auto& f : h.fingers) finger_names.push_back(f.name);
    for (const auto& s : h.servos) servo_names.push_back(s.name);
    for (const auto& s : h.sensors) sensor_names.push_back(s.name);

    // ---- servos first: fingers and the palm refer to them ----
    if (h.servos.empty()) fail("servos", "at least one servo is required");
    unique_names("servos", h.servos, "servo");
    std::map<int, size_t> channels;
    for (size_t i = 0; i < h.servos.size(); ++i) {
      const Servo& s = h.servos[i];
      const std::string p = elem("servos", i);
      if (s.channel < 0 || s.channel > 255)
        fail(p + ".channel", "must lie in [0, 255], got " + std::to_string(s.channel));
      auto [it, fresh] = channels.emplace(s.channel, i);
      if (!fresh)
        fail(p + ".channel", "PWM channel " + std::to_string(s.channel) + " is already used by " +
                                 elem("servos", it->second) + " ('" + h.servos[it->second].name +
                                 "')");
      bounded(p + ".pulse_min_us", s.pulse_min_us, kUs);
      bounded(p + ".pulse_neutral_us", s.pulse_neutral_us, kUs);
      bounded(p + ".pulse_max_us", s.pulse_max_us, kUs);
      bounded(p + ".period_us", s.period_us, kUs);
      less("pulse_min_us", s.pulse_min_us, p + ".pulse_neutral_us", s.pulse_neutral_us, kUs, true);
      less("pulse_neutral_us", s.pulse_neutral_us, p + ".pulse_max_us", s.pulse_max_us, kUs, true);
      less("pulse_max_us", s.pulse_max_us, p + ".period_us", s.period_us, kUs, false);
      bounded(p + ".travel_deg", s.travel_rad, kDeg);
      if (s.direction != 1 && s.direction != -1)
        fail(p + ".direction", "must be 1 or -1, got " + std::to_string(s.direction));
      bounded(p + ".stall_torque_nmm", s.stall_torque_nm, kNmm);
    }

    // ---- palm ----
    const Palm& pm = h.palm;
    if (pm.frames.empty())
      fail("palm.frames", "at least the fixed middle frame (side 0) is required");
    // A fixed palm (only the side-0 frame) needs no palm servo; without one, l1, d, b and the
    // pulley may be absent (0). A palm with a moving frame needs its servo and all four.
    const PalmFrame* moving = nullptr;
    for (const auto& f : pm.frames)
      if (f.side != 0 && !moving) moving = &f;
    const bool fixed_without_servo = !moving && pm.servo.empty();
    if (moving && pm.servo.empty())
      fail("palm.servo", "a palm with moving frames (frame '" + moving->name + "', side " +
                             std::to_string(moving->side) +
                             ") needs its palm servo: name one of the servos (a fixed palm, "
                             "with only the side-0 frame, may leave it out)");
    bounded_or_absent("palm.hole_radius_l1_mm", pm.hole_radius_l1_m, kMm, fixed_without_servo);
    bounded_or_absent("palm.layer_offset_d_mm", pm.layer_offset_d_m, kMm, fixed_without_servo);
    bounded_or_absent("palm.plate_thickness_b_mm", pm.plate_thickness_b_m, kMm, true);
    if (pm.layer_offset_d_m > 0 && !(pm.plate_thickness_b_m < pm.layer_offset_d_m))
      fail("palm.plate_thickness_b_mm",
           "must be less than layer_offset_d_mm (" + num(pm.layer_offset_d_m * 1e3) +
               " mm) or adjacent plates collide, got " + num(pm.plate_thickness_b_m * 1e3));
    bounded_or_absent("palm.pulley_radius_mm", pm.pulley_radius_m, kMm, fixed_without_servo);
    if (!pm.servo.empty())
      reference("palm.servo", pm.servo, h.servo_index(pm.servo), "servo", servo_names);

    unique_names("palm.frames", pm.frames, "frame");
    int middle = -1;
    std::map<int, size_t> layers;
    for (size_t i = 0; i < pm.frames.size(); ++i) {
      const PalmFrame& f = pm.frames[i];
      const std::string p = elem("palm.frames", i);
      if (f.side != -1 && f.side != 0 && f.side != 1)
        fail(p + ".side", "must be 1 (thumb side), 0 (fixed middle) or -1 (little side), got " +
                              std::to_string(f.side));
      if (f.side == 0) {
        if (middle >= 0)
          fail(p + ".side", "exactly one frame may have side 0 (the fixed middle frame); '" +
                                pm.frames[middle].name + "' already has it");
        middle = static_cast<int>(i);
      }
      if (f.layer < -kMaxLayer || f.layer > kMaxLayer)
        fail(p + ".layer", "must lie in [" + std::to_string(-kMaxLayer) + ", " +
                               std::to_string(kMaxLayer) + "], got " + std::to_string(f.layer));
      auto [it, fresh] = layers.emplace(f.layer, i);
      if (!fresh)
        fail(p + ".layer", "layer " + std::to_string(f.layer) + " is already taken by frame '" +
                               pm.frames[it->second].name + "' (each frame has its own plate)");
      bounded(p + ".abduction_min_deg", f.abduction_min_rad, kDeg);
      bounded(p + ".abduction_max_deg", f.abduction_max_rad, kDeg);
      less("abduction_min_deg", f.abduction_min_rad, p + ".abduction_max_deg", f.abduction_max_rad,
           kDeg, false);
      if (f.side == 0 && (f.abduction_min_rad != 0 || f.abduction_max_rad != 0))
        fail(p + ".abduction_max_deg",
             "the fixed middle frame (side 0) does not rotate: its abduction limits must be 0");
      bounded(p + ".hole_angle_deg", f.hole_angle_rad, kDeg);
    }
    if (middle < 0)
      fail("palm.frames", "exactly one frame must have side 0 (the fixed middle frame); none has");
    const PalmFrame& mid = pm.frames[middle];
    // Frames on one side stack outward from the middle: |layer − middle layer| grows by one per
    // frame, all on the same side of the middle layer.
    auto outward_of = [&](const PalmFrame& inner, const PalmFrame& outer) {
      if (outer.side == 0) return false;
      if (inner.side != 0 && inner.side != outer.side) return false;
      const int di = inner.layer - mid.layer, d_o = outer.layer - mid.layer;
      return std::abs(d_o) == std::abs(di) + 1 && (di == 0 || (di > 0) == (d_o > 0));
    };
    for (size_t i = 0; i < pm.frames.size(); ++i) {
      const PalmFrame& f = pm.frames[i];
      if (f.side == 0) continue;
      bool has_inner = false;
      for (const auto& g : pm.frames) has_inner = has_inner || outward_of(g, f);
      if (!has_inner)
        fail(elem("palm.frames", i) + ".layer",
             "frame '" + f.name + "' (side " + std::to_string(f.side) + ", layer " +
                 std::to_string(f.layer) + ") has no inner neighbour: layers must step by one " +
                 "outward from the middle frame's layer " + std::to_string(mid.layer) +
                 " on the frame's own side");
    }

    std::vector<bool> sprung(pm.frames.size(), false), routed(pm.frames.size(), false);
    for (size_t i = 0; i < pm.springs.size(); ++i) {
      const PalmSpring& s = pm.springs[i];
      const std::string p = elem("palm.springs", i);
      const int a = h.frame_index(s.inner), b = h.frame_index(s.outer);
      reference(p + ".inner", s.inner, a, "frame", frame_names);
      reference(p + ".outer", s.outer, b, "frame", frame_names);
      if (!outward_of(pm.frames[a], pm.frames[b]))
        fail(p + ".outer", "frame '" + s.outer + "' is not the next frame outward from '" +
                               s.inner + "' (a palm spring joins adjacent layers, inner to outer)");
      sprung[b] = true;
      torsion(p + ".spring", s.spring);
    }
    std::set<std::string> tendon_names;
    for (size_t i = 0; i < pm.tendons.size(); ++i) {
      const PalmTendon& t = pm.tendons[i];
      const std::string p = elem("palm.tendons", i);
      name(p + ".name", t.name);
      if (!tendon_names.insert(t.name).second)
        fail(p + ".name", "duplicate tendon name '" + t.name + "'");
      if (t.route.size() < 2)
        fail(p + ".route",
             "a palm tendon runs from the middle frame through at least one outer "
             "frame (2 or more names)");
      for (size_t j = 0; j < t.route.size(); ++j)
        reference(elem(p + ".route", j), t.route[j], h.frame_index(t.route[j]), "frame",
                  frame_names);
      if (h.frame_index(t.route[0]) != middle)
        fail(elem(p + ".route", 0), "a palm tendon starts at the fixed middle frame '" + mid.name +
                                        "', got '" + t.route[0] + "'");
      for (size_t j = 1; j < t.route.size(); ++j) {
        const int a = h.frame_index(t.route[j - 1]), b = h.frame_index(t.route[j]);
        if (!outward_of(pm.frames[a], pm.frames[b]))
          fail(elem(p + ".route", j),
               "frame '" + t.route[j] + "' is not the next frame outward from '" + t.route[j - 1] +
                   "' (a route goes outward through adjacent layers on one side)");
        routed[b] = true;
      }
    }
    for (size_t i = 0; i < pm.frames.size(); ++i) {
      if (pm.frames[i].side == 0) continue;
      if (!sprung[i])
        fail("palm.springs", "frame '" + pm.frames[i].name +
                                 "' has no spring opening it (a palm spring with outer: " +
                                 pm.frames[i].name + ")");
      if (!routed[i])
        fail("palm.tendons",
             "frame '" + pm.frames[i].name + "' is on no palm tendon route, so nothing closes it");
    }

    // ---- sensors ----
    unique_names("sensors", h.sensors, "sensor");
    for (size_t i = 0; i < h.sensors.size(); ++i) {
      const Sensor& s = h.sensors[i];
      const std::string p = elem("sensors", i);
      reference(p + ".finger", s.finger, h.finger_index(s.finger), "finger", finger_names);
      bounded(p + ".full_scale_n", s.full_scale_n, kN);
      const SensorFrontEnd& fe = s.front_end;
      bounded(p + ".front_end.v_ref_v", fe.v_ref_v, kV);
      bounded(p + ".front_end.feedback_resistance_ohm", fe.feedback_resistance_ohm, kOhm);
      if (fe.adc_bits < 8 || fe.adc_bits > 16)
        fail(p + ".front_end.adc_bits", "must lie in [8, 16], got " + std::to_string(fe.adc_bits));
      bounded(p + ".front_end.adc_reference_v", fe.adc_reference_v, kV);
    }

    // ---- fingers ----
    if (h.fingers.empty()) fail("fingers", "at least one finger is required");
    if (h.fingers.size() > kMaxFingers)
      fail(elem("fingers", kMaxFingers), "at most " + std::to_string(kMaxFingers) +
                                             " fingers, got " + std::to_string(h.fingers.size()));
    unique_names("fingers", h.fingers, "finger");
    for (size_t i = 0; i < h.fingers.size(); ++i) {
      const Finger& f = h.fingers[i];
      const std::string p = elem("fingers", i);
      reference(p + ".frame", f.frame, h.frame_index(f.frame), "frame", frame_names);
      for (int k = 0; k < 3; ++k) {
        bounded(elem(p + ".mount.position_mm", k), f.mount.position_m[k], kMm);
        bounded(elem(p + ".mount.rpy_deg", k), f.mount.rpy_rad[k], kDeg);
        bounded(elem(p + ".base.axis", k), f.base.axis[k], kNone);
      }
      const double n = f.base.axis.norm();
      if (!(std::fabs(n - 1.0) <= 1e-12))
        fail(p + ".base.axis", "must be a unit vector, got norm " + num(n));
      bounded(p + ".base.min_deg", f.base.min_rad, kDeg);
      bounded(p + ".base.max_deg", f.base.max_rad, kDeg);
      less("min_deg", f.base.min_rad, p + ".base.max_deg", f.base.max_rad, kDeg, true);
      torsion(p + ".base.spring", f.base.spring);
      bounded(p + ".tendon_pulley_radius_mm", f.tendon_pulley_radius_m, kMm);
      name(p + ".servo", f.servo);
      reference(p + ".servo", f.servo, h.servo_index(f.servo), "servo", servo_names);
      if (f.servo == pm.servo)
        fail(p + ".servo", "servo '" + f.servo + "' already drives the palm (palm.servo)");
      if (!f.sensor.empty()) {
        const int s = h.sensor_index(f.sensor);
        reference(p + ".sensor", f.sensor, s, "sensor", sensor_names);
        if (h.sensors[s].finger != f.name)
          fail(p + ".sensor", "sensor '" + f.sensor + "' is mounted on finger '" +
                                  h.sensors[s].finger + "', not on '" + f.name + "'");
      }
      if (f.phalanges.empty()) fail(p + ".phalanges", "a finger needs at least one phalanx");
      if (f.phalanges.size() > kMaxPhalangesPerFinger)
        fail(elem(p + ".phalanges", kMaxPhalangesPerFinger),
             "at most " + std::to_string(kMaxPhalangesPerFinger) + " phalanges per finger, got " +
                 std::to_string(f.phalanges.size()));
      for (size_t j = 0; j < f.phalanges.size(); ++j) {
        const Phalanx& ph = f.phalanges[j];
        const std::string q = elem(p + ".phalanges", j);
        bounded(q + ".length_mm", ph.length_m, kMm);
        bounded(q + ".thickness_mm", ph.thickness_m, kMm);
        bounded(q + ".width_mm", ph.width_m, kMm);
        bounded(q + ".joint_min_deg", ph.joint_min_rad, kDeg);
        bounded(q + ".joint_max_deg", ph.joint_max_rad, kDeg);
        less("joint_min_deg", ph.joint_min_rad, q + ".joint_max_deg", ph.joint_max_rad, kDeg, true);
        bounded(q + ".contact_at", ph.contact_at, kNone);
        bounded(q + ".tendon_moment_arm_mm", ph.tendon_moment_arm_m, kMm);
        const DorsalSpring& d = ph.dorsal;
        const std::string dp = q + ".dorsal_spring";
        bounded(dp + ".anchor_proximal_mm", d.anchor_proximal_m, kMm);
        bounded(dp + ".anchor_distal_mm", d.anchor_distal_m, kMm);
        bounded(dp + ".bearing_radius_mm", d.bearing_radius_m, kMm);
        if (!(d.bearing_radius_m < std::min(d.anchor_proximal_m, d.anchor_distal_m)))
          fail(dp + ".bearing_radius_mm",
               "must be smaller than both anchor distances (the spring wraps on the bearing "
               "between its anchors), got " +
                   num(d.bearing_radius_m * 1e3) + " mm");
        bounded(dp + ".alpha0_deg", d.alpha0_rad, kDeg);
        bounded(dp + ".rate_n_per_mm", d.rate_n_per_m, kNPerMm);
        bounded(dp + ".free_length_mm", d.free_length_m, kMm);
      }
    }

    // ---- contact, control, envelope ----
    bounded("contact.friction_mu", h.contact.friction_mu, kNone);
    const Control& c = h.control;
    bounded("control.thumb_force_setpoint_n", c.thumb_force_setpoint_n, kN);
    bounded("control.kp_deg_per_n", c.kp_deg_per_n, kDegPerN);
    bounded("control.kd_deg_s_per_n", c.kd_deg_s_per_n, kDegSPerN);
    bounded("control.loop_period_ms", c.loop_period_s, kMs);
    bounded("control.output_clamp_deg", c.output_clamp_deg, kPlainDeg);
    bounded("control.max_fingertip_force_n", c.max_fingertip_force_n, kN);
    bounded("control.max_tendon_tension_n", c.max_tendon_tension_n, kN);
    if (!(c.thumb_force_setpoint_n <= c.max_fingertip_force_n))
      fail("control.thumb_force_setpoint_n", "must not exceed max_fingertip_force_n (" +
                                                 num(c.max_fingertip_force_n) + " N), got " +
                                                 num(c.thumb_force_setpoint_n));
    bounded("envelope.length_mm", h.envelope.length_m, kMm);
    bounded("envelope.width_mm", h.envelope.width_m, kMm);
    bounded("envelope.thickness_mm", h.envelope.thickness_m, kMm);
  }

 private:
  const Hand& h_;
  const std::string& file_;
  const LineMap* lines_;
};

// ---------------------------------------------------------------------------------------------
// Writing: the hand as an ordered tree in file units; keys beginning with '#' are comments.
Json num(double si, const Unit& u) {
  return file_value(si, u) + 0.0;
}
Json vec(const Eigen::Vector3d& v, const Unit& u) {
  Json a = Json::array();
  for (int i = 0; i < 3; ++i) a.push_back(num(v[i], u));
  return a;
}

Json torsion_tree(const TorsionSpring& s) {
  Json j = Json::object();
  if (s.geometry) {
    const auto& g = *s.geometry;
    const double d = file_value(g.wire_diameter_m, kMm), od = file_value(g.outer_diameter_m, kMm);
    const double n = file_value(g.total_coils, kNone);
    // The rate a reader will resolve, from the values as written.
    TorsionSpringGeometry w = g;
    w.wire_diameter_m = d * kMm.to_si;
    w.outer_diameter_m = od * kMm.to_si;
    w.total_coils = n;
    char buf[96];
    std::snprintf(buf, sizeof buf, "by wire geometry: resolves to %.4g N·mm/rad",
                  torsion_rate_nm_per_rad(w) * 1e3);
    j["#rate"] = buf;
    j["wire_diameter_mm"] = d;
    j["outer_diameter_mm"] = od;
    j["total_coils"] = n;
    j["free_leg_angle_deg"] = num(g.free_leg_angle_rad, kDeg);
    j["material"] = wire_material_name(g.material);
  } else {
    j["rate_nmm_per_rad"] = num(s.rate_nm_per_rad, kNmmPerRad);
  }
  j["unloaded_angle_deg"] = num(s.unloaded_angle_rad, kDeg);
  return j;
}

Json hand_tree(const Hand& h) {
  Json t = Json::object();
  t["schema_version"] = 1;
  t["name"] = h.name;

  Json palm = Json::object();
  const Palm& p = h.palm;
  // A fixed palm without servo (only the side-0 frame) writes only the mechanism numbers it was
  // given (0 = not given), so reading and writing stay exact inverses for it too.
  const bool moves =
      std::any_of(p.frames.begin(), p.frames.end(), [](const PalmFrame& f) { return f.side != 0; });
  const bool fixed_without_servo = !moves && p.servo.empty();
  if (fixed_without_servo) {
    palm["#1"] = "fixed palm: only the middle frame (side 0) and no palm servo";
  } else {
    palm["#1"] =
        "l1: tendon-hole distance from the base axis; d: plate offset between adjacent "
        "layers; b: plate thickness";
  }
  auto dim = [&](const char* key, double v) {
    if (!fixed_without_servo || v != 0) palm[key] = num(v, kMm);
  };
  dim("hole_radius_l1_mm", p.hole_radius_l1_m);
  dim("layer_offset_d_mm", p.layer_offset_d_m);
  dim("plate_thickness_b_mm", p.plate_thickness_b_m);
  dim("pulley_radius_mm", p.pulley_radius_m);
  if (!p.servo.empty()) palm["servo"] = p.servo;
  palm["#2"] =
      "side: 1 thumb side, 0 the fixed middle frame, -1 little side; hole_angle_deg is "
      "measured from +y towards the frame's own side";
  palm["frames"] = Json::array();
  for (const auto& f : p.frames) {
    Json j = Json::object();
    j["name"] = f.name;
    j["side"] = f.side;
    j["layer"] = f.layer;
    j["abduction_min_deg"] = num(f.abduction_min_rad, kDeg);
    j["abduction_max_deg"] = num(f.abduction_max_rad, kDeg);
    j["hole_angle_deg"] = num(f.hole_angle_rad, kDeg);
    palm["frames"].push_back(j);
  }
  palm["springs"] = Json::array();
  for (const auto& s : p.springs) {
    Json j = Json::object();
    j["inner"] = s.inner;
    j["outer"] = s.outer;
    j["spring"] = torsion_tree(s.spring);
    palm["springs"].push_back(j);
  }
  palm["tendons"] = Json::array();
  for (const auto& s : p.tendons) {
    Json j = Json::object();
    j["name"] = s.name;
    j["route"] = Json::array();
    for (const auto& r : s.route) j["route"].push_back(r);
    palm["tendons"].push_back(j);
  }
  t["#palm"] = fixed_without_servo
                   ? "Fixed palm: one rigid metacarpal frame, nothing folds"
                   : "Fan-shaped folding palm: metacarpal frames, springs that open them, tendons "
                     "that close them";
  t["palm"] = palm;

  t["#fingers"] = "Fingers, thumb first; phalanges proximal first, one flexion joint each";
  t["fingers"] = Json::array();
  for (const auto& f : h.fingers) {
    Json j = Json::object();
    j["name"] = f.name;
    j["frame"] = f.frame;
    j["mount"] = Json::object();
    j["mount"]["position_mm"] = vec(f.mount.position_m, kMm);
    j["mount"]["rpy_deg"] = vec(f.mount.rpy_rad, kDeg);
    j["base"] = Json::object();
    j["base"]["axis"] = vec(f.base.axis, kNone);
    j["base"]["min_deg"] = num(f.base.min_rad, kDeg);
    j["base"]["max_deg"] = num(f.base.max_rad, kDeg);
    j["base"]["spring"] = torsion_tree(f.base.spring);
    j["tendon_pulley_radius_mm"] = num(f.tendon_pulley_radius_m, kMm);
    j["servo"] = f.servo;
    if (!f.sensor.empty()) j["sensor"] = f.sensor;
    j["phalanges"] = Json::array();
    for (const auto& ph : f.phalanges) {
      Json q = Json::object();
      q["length_mm"] = num(ph.length_m, kMm);
      q["thickness_mm"] = num(ph.thickness_m, kMm);
      q["width_mm"] = num(ph.width_m, kMm);
      q["joint_min_deg"] = num(ph.joint_min_rad, kDeg);
      q["joint_max_deg"] = num(ph.joint_max_rad, kDeg);
      q["contact_at"] = num(ph.contact_at, kNone);
      q["tendon_moment_arm_mm"] = num(ph.tendon_moment_arm_m, kMm);
      Json d = Json::object();
      d["anchor_proximal_mm"] = num(ph.dorsal.anchor_proximal_m, kMm);
      d["anchor_distal_mm"] = num(ph.dorsal.anchor_distal_m, kMm);
      d["bearing_radius_mm"] = num(ph.dorsal.bearing_radius_m, kMm);
      d["alpha0_deg"] = num(ph.dorsal.alpha0_rad, kDeg);
      d["rate_n_per_mm"] = num(ph.dorsal.rate_n_per_m, kNPerMm);
      d["free_length_mm"] = num(ph.dorsal.free_length_m, kMm);
      q["dorsal_spring"] = d;
      j["phalanges"].push_back(q);
    }
    t["fingers"].push_back(j);
  }

  t["#servos"] = "PWM servos: the pulse width maps linearly to travel_deg";
  t["servos"] = Json::array();
  for (const auto& s : h.servos) {
    Json j = Json::object();
    j["name"] = s.name;
    j["model"] = s.model;
    j["channel"] = s.channel;
    j["pulse_min_us"] = num(s.pulse_min_us, kUs);
    j["pulse_neutral_us"] = num(s.pulse_neutral_us, kUs);
    j["pulse_max_us"] = num(s.pulse_max_us, kUs);
    j["period_us"] = num(s.period_us, kUs);
    j["travel_deg"] = num(s.travel_rad, kDeg);
    j["direction"] = s.direction;
    j["stall_torque_nmm"] = num(s.stall_torque_nm, kNmm);
    t["servos"].push_back(j);
  }

  t["#sensors"] = "Fingertip force sensors; front end V_out = -v_ref * R_F / R_S";
  t["sensors"] = Json::array();
  for (const auto& s : h.sensors) {
    Json j = Json::object();
    j["name"] = s.name;
    j["finger"] = s.finger;
    j["model"] = s.model;
    j["full_scale_n"] = num(s.full_scale_n, kN);
    Json fe = Json::object();
    fe["v_ref_v"] = num(s.front_end.v_ref_v, kV);
    fe["feedback_resistance_ohm"] = num(s.front_end.feedback_resistance_ohm, kOhm);
    fe["adc_bits"] = s.front_end.adc_bits;
    fe["adc_reference_v"] = num(s.front_end.adc_reference_v, kV);
    j["front_end"] = fe;
    t["sensors"].push_back(j);
  }

  t["contact"] = Json::object();
  t["contact"]["friction_mu"] = num(h.contact.friction_mu, kNone);
  const Control& c = h.control;
  t["#control"] = "Thumb force control and safety limits, as the firmware runs them";
  Json cj = Json::object();
  cj["thumb_force_setpoint_n"] = num(c.thumb_force_setpoint_n, kN);
  cj["kp_deg_per_n"] = num(c.kp_deg_per_n, kDegPerN);
  cj["kd_deg_s_per_n"] = num(c.kd_deg_s_per_n, kDegSPerN);
  cj["loop_period_ms"] = num(c.loop_period_s, kMs);
  cj["output_clamp_deg"] = num(c.output_clamp_deg, kPlainDeg);
  cj["max_fingertip_force_n"] = num(c.max_fingertip_force_n, kN);
  cj["max_tendon_tension_n"] = num(c.max_tendon_tension_n, kN);
  t["control"] = cj;
  t["#envelope"] = "Outer dimensions the design must fit (y, x, z)";
  t["envelope"] = Json::object();
  t["envelope"]["length_mm"] = num(h.envelope.length_m, kMm);
  t["envelope"]["width_mm"] = num(h.envelope.width_m, kMm);
  t["envelope"]["thickness_mm"] = num(h.envelope.thickness_m, kMm);
  return t;
}

bool plain_safe(const std::string& s) {
  if (s.empty()) return false;
  if (!(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (unsigned char c : s)
    if (!(std::isalnum(c) || c == '_' || c == '-' || c == '.')) return false;
  std::string l = s;
  std::transform(l.begin(), l.end(), l.begin(), [](unsigned char c) { return std::tolower(c); });
  static const std::set<std::string> reserved = {"true", "false", "yes", "no",  "on", "off",
                                                 "null", "y",     "n",   "inf", "nan"};
  return !reserved.count(l);
}

std::string yaml_string(const std::string& s) {
  if (plain_safe(s)) return s;
  std::string o = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"':
        o += "\\\"";
        break;
      case '\\':
        o += "\\\\";
        break;
      case '\n':
        o += "\\n";
        break;
      case '\t':
        o += "\\t";
        break;
      default:
        if (c < 0x20 || c == 0x7f) {
          char b[8];
          std::snprintf(b, sizeof b, "\\x%02x", c);
          o += b;
        } else {
          o += static_cast<char>(c);
        }
    }
  }
  return o + "\"";
}

std::string yaml_scalar(const Json& v) {
  if (v.is_string()) return yaml_string(v.get<std::string>());
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  return format_number(v.get<double>());
}

void emit_map(const Json& obj, int indent, std::string& out) {
  const std::string ind(indent, ' ');
  for (const auto& [k, v] : obj.items()) {
    if (!k.empty() && k[0] == '#') {
      out += ind + "# " + v.get<std::string>() + "\n";
    } else if (v.is_object()) {
      if (v.empty()) {
        out += ind + k + ": {}\n";
      } else {
        out += ind + k + ":\n";
        emit_map(v, indent + 2, out);
      }
    } else if (v.is_array()) {
      const bool scalars =
          std::all_of(v.begin(), v.end(), [](const Json& e) { return !e.is_structured(); });
      if (v.empty()) {
        out += ind + k + ": []\n";
      } else if (scalars) {
        std::string s;
        for (const auto& e : v) s += (s.empty() ? "" : ", ") + yaml_scalar(e);
        out += ind + k + ": [" + s + "]\n";
      } else {
        out += ind + k + ":\n";
        for (const auto& e : v) {
          std::string item;
          emit_map(e, indent + 4, item);
          item.replace(indent + 2, 2, "- ");  // first key joins the dash
          out += item;
        }
      }
    } else {
      out += ind + k + ": " + yaml_scalar(v) + "\n";
    }
  }
}

Json strip_comments(const Json& j) {
  if (j.is_object()) {
    Json o = Json::object();
    for (const auto& [k, v] : j.items())
      if (k.empty() || k[0] != '#') o[k] = strip_comments(v);
    return o;
  }
  if (j.is_array()) {
    Json a = Json::array();
    for (const auto& e : j) a.push_back(strip_comments(e));
    return a;
  }
  return j;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
void validate_hand(const Hand& hand, const std::string& source_name) {
  Validator(hand, source_name, nullptr).run();
}

Hand parse_hand_yaml(const std::string& text, const std::string& source_name) {
  Reader r(source_name);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    r.fail(e.mark.line + 1, "", "YAML syntax error: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull())
    r.fail(0, "", "empty hand file (expected a mapping with name, palm, fingers, servos, ...)");
  if (!root.IsMap())
    r.fail(line_of(root), "", "expected a mapping at the top level, got " + kind_of(root));
  Hand h;
  try {
    h = read_hand(r, root);
  } catch (const YAML::Exception& e) {  // defensive: yaml-cpp accessors should not throw here
    r.fail(e.mark.line + 1, "", std::string("malformed YAML: ") + e.what());
  }
  Validator(h, source_name, &r.lines).run();
  return h;
}

Hand load_hand_file(const std::string& path) {
  return parse_hand_yaml(io::read_file(path), path);
}

std::string hand_to_yaml(const Hand& hand) {
  std::string out =
      "# foldhand hand description (schema: model/hand/hand-file.md). Units are in the key names:\n"
      "# mm, deg, N, N/mm (extension springs), N·mm/rad (torsion springs), N·mm (torque), µs.\n";
  emit_map(hand_tree(hand), 0, out);
  return out;
}

std::string canonical_hand_sha256(const Hand& hand) {
  return io::sha256_hex(hand_to_yaml(hand));
}

std::string hand_to_json(const Hand& hand) {
  Json j = strip_comments(hand_tree(hand));
  // Resolved values a reader of the JSON would otherwise recompute.
  Json resolved = Json::object();
  Json base = Json::array();
  for (const auto& f : hand.fingers) base.push_back(f.base.spring.rate_nm_per_rad * 1e3);
  resolved["finger_base_rates_nmm_per_rad"] = base;
  Json palm = Json::array();
  for (const auto& s : hand.palm.springs) palm.push_back(s.spring.rate_nm_per_rad * 1e3);
  resolved["palm_spring_rates_nmm_per_rad"] = palm;
  j["resolved"] = resolved;
  j["hand_sha256"] = canonical_hand_sha256(hand);
  return j.dump(2) + "\n";
}

}  // namespace foldhand::model
