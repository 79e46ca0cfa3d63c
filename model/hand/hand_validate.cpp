// Validating a Hand: the schema's bounds and string rules, and the relations between keys
// (see hand_yaml.hpp, validate_hand, and hand-file.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "model/hand/hand_internal.hpp"
#include "model/hand/hand_schema.hpp"
#include "model/hand/hand_validate.hpp"
#include "model/hand/spring_rate.hpp"
#include "model/io/input_error.hpp"
#include "model/io/text_format.hpp"
#include "model/io/utf8.hpp"
#include "model/kinematics/finger_chain.hpp"
#include "model/util/nearest_word.hpp"

namespace foldhand::model::inline hand {
namespace {

using detail::LineMap;
using schema::Bound;
using schema::Field;
using schema::file_value;
using schema::format_number;
using schema::kDeg;
using schema::Kind;
using schema::kNmmPerRad;
using schema::kUs;
using schema::Record;
using schema::Unit;
using schema::unit_suffix;
using util::join_list;
using util::nearest;

// Integer keys and list sizes (documented beside the number bounds).
constexpr int kMaxLayer = 64;       // |layer|
constexpr size_t kMaxFingers = 16;  // fingers[]
// fingers[].phalanges[]: as many as a FingerChain holds (its fixed-size joint arrays), so a hand
// that validates is one every command can evaluate.
constexpr size_t kMaxPhalangesPerFinger = static_cast<size_t>(model::kMaxPhalanges);
constexpr size_t kMaxTextBytes = 256;  // every string

std::string elem(const std::string& path, size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

// Calls f(field, dotted path, record) for every leaf field of the hand (numbers, integers,
// strings, vectors, string lists), in schema order, with list elements by index.
template <typename F>
void walk(const Record& rec, const void* obj, const std::string& prefix, F&& f) {
  void* r = const_cast<void*>(obj);  // the accessors are shared with the setter; nothing is written
  for (const auto& fd : rec.fields) {
    const std::string p = prefix.empty() ? fd.key : prefix + "." + fd.key;
    if (fd.kind == Kind::kRecord) {
      walk(*fd.record, fd.child(r), p, f);
    } else if (fd.kind == Kind::kRecordList) {
      for (size_t i = 0; i < fd.size(r); ++i) walk(*fd.record, fd.element(r, i), elem(p, i), f);
    } else {
      f(fd, p, r);
    }
  }
}

// The consistency checks of a Hand (hand_yaml.hpp, validate_hand). Every number's plausibility
// bound and every string's well-formedness come from the schema (a walk over hand_schema's
// table); the relations between keys, references by name, the palm's topology and list sizes are
// checked here, each on the key that is wrong.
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

  static std::string num(double v) { return io::fmt("%.6g", v); }
  // v is SI; messages speak in the file's unit.
  void finite(const std::string& key, double v) const {
    if (!std::isfinite(v)) fail(key, "every number must be finite, got " + num(v));
  }
  // The key's plausibility bound (the schema's), checked on the value in the file's unit. A
  // value read from a file passed the same check in the reader; the slack of 1e-12 only absorbs
  // the rounding of SI → file unit, so that a file's exact bound stays accepted here.
  void bounded(const std::string& key, double v, const Unit& u, const Bound* b) const {
    finite(key, v);
    if (!b) return;
    const double f = v / u.to_si;
    const double a = b->either_sign ? std::fabs(f) : f;
    const double slack = 1e-12 * std::max({std::fabs(b->lo), std::fabs(b->hi), 1e-300});
    const bool ok =
        std::isfinite(f) && a >= b->lo - slack && a <= b->hi + slack && !(b->either_sign && f == 0);
    if (!ok) fail(key, b->expected(u) + ", got " + format_number(file_value(v, u)));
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
    if (s.geometry) {
      const auto& g = *s.geometry;
      if (!(g.outer_diameter_m > 2 * g.wire_diameter_m))
        fail(p + ".outer_diameter_mm",
             "must exceed twice the wire diameter (" + num(2e3 * g.wire_diameter_m) +
                 " mm) so the coil has an inner bore, got " + num(g.outer_diameter_m * 1e3));
      if (g.material != WireMaterial::kMusicWire && g.material != WireMaterial::kStainless302)
        fail(p + ".material", "unknown wire material");
      const double k = torsion_rate_nm_per_rad(g);
      if (!(std::fabs(s.rate_nm_per_rad - k) <= 1e-9 * k))
        fail(p, "rate " + num(s.rate_nm_per_rad * 1e3) +
                    " N·mm/rad does not match the rate from its wire geometry, " + num(k * 1e3) +
                    " N·mm/rad");
    }
    if (!s.geometry) return;
    if (const Bound* b = schema::bound_of(p + ".rate_nmm_per_rad");
        b && !b->admits(s.rate_nm_per_rad / kNmmPerRad.to_si)) {
      // The rate is resolved, not written: name the spring and say where the number came from.
      fail(p, "its wire geometry resolves to a rate of " + num(s.rate_nm_per_rad * 1e3) +
                  " N·mm/rad; " + b->expected(kNmmPerRad));
    }
  }

  // Every string first, so that no later message echoes ill-formed text; then every number
  // within its bound, so that the relations below compare finite, plausible values.
  void texts() const {
    walk(schema::hand_record(), &h_, "", [&](const Field& f, const std::string& p, void* rec) {
      if (f.kind == Kind::kString) text(p, *f.string(rec));
      if (f.kind == Kind::kStringList) {
        const auto& v = *f.strings(rec);
        for (size_t j = 0; j < v.size(); ++j) text(elem(p, j), v[j]);
      }
    });
  }
  void bounds() const {
    walk(schema::hand_record(), &h_, "", [&](const Field& f, const std::string& p, void* rec) {
      if (f.present && !f.present(rec)) return;
      const Bound* bound = f.bound ? &*f.bound : nullptr;
      if (f.kind == Kind::kNumber) bounded(p, *f.number(rec), f.unit, bound);
      if (f.kind == Kind::kVector3)
        for (int k = 0; k < 3; ++k) bounded(elem(p, k), (*f.vector(rec))[k], f.unit, bound);
    });
  }

  // Frames on one side stack outward from the middle: |layer − middle layer| grows by one per
  // frame, all on the same side of the middle layer.
  bool outward_of(const PalmFrame& inner, const PalmFrame& outer) const {
    const PalmFrame& mid = h_.palm.frames[middle_];
    if (outer.side == 0) return false;
    if (inner.side != 0 && inner.side != outer.side) return false;
    const int di = inner.layer - mid.layer, d_o = outer.layer - mid.layer;
    return std::abs(d_o) == std::abs(di) + 1 && (di == 0 || (di > 0) == (d_o > 0));
  }

  void run() {
    const Hand& h = h_;
    texts();
    bounds();
    name("name", h.name);
    for (const auto& f : h.palm.frames) frame_names_.push_back(f.name);
    for (const auto& f : h.fingers) finger_names_.push_back(f.name);
    for (const auto& s : h.servos) servo_names_.push_back(s.name);
    for (const auto& s : h.sensors) sensor_names_.push_back(s.name);
    servos();  // first: fingers and the palm refer to them
    palm_frames();
    palm_springs_and_tendons();
    sensors();
    fingers();
    limits();
  }

  // Servos: names, channels, pulse timing, direction.
  void servos() {
    const Hand& h = h_;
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
      less("pulse_min_us", s.pulse_min_us, p + ".pulse_neutral_us", s.pulse_neutral_us, kUs, true);
      less("pulse_neutral_us", s.pulse_neutral_us, p + ".pulse_max_us", s.pulse_max_us, kUs, true);
      less("pulse_max_us", s.pulse_max_us, p + ".period_us", s.period_us, kUs, false);
      if (s.direction != 1 && s.direction != -1)
        fail(p + ".direction", "must be 1 or -1, got " + std::to_string(s.direction));
    }
  }

  // The palm: its servo and mechanism, and the frames' sides and layers.
  void palm_frames() {
    const Hand& h = h_;
    // ---- palm ----
    const Palm& pm = h.palm;
    if (pm.frames.empty())
      fail("palm.frames", "at least the fixed middle frame (side 0) is required");
    // A fixed palm (only the side-0 frame) needs no palm servo; without one, l1, d, b and the
    // pulley may be absent (0). A palm with a moving frame needs its servo and all four.
    const PalmFrame* moving = nullptr;
    for (const auto& f : pm.frames)
      if (f.side != 0 && !moving) moving = &f;
    if (moving && pm.servo.empty())
      fail("palm.servo", "a palm with moving frames (frame '" + moving->name + "', side " +
                             std::to_string(moving->side) +
                             ") needs its palm servo: name one of the servos (a fixed palm, "
                             "with only the side-0 frame, may leave it out)");
    if (pm.layer_offset_d_m > 0 && !(pm.plate_thickness_b_m < pm.layer_offset_d_m))
      fail("palm.plate_thickness_b_mm",
           "must be less than layer_offset_d_mm (" + num(pm.layer_offset_d_m * 1e3) +
               " mm) or adjacent plates collide, got " + num(pm.plate_thickness_b_m * 1e3));
    if (!pm.servo.empty())
      reference("palm.servo", pm.servo, h.servo_index(pm.servo), "servo", servo_names_);

    unique_names("palm.frames", pm.frames, "frame");
    middle_ = -1;
    std::map<int, size_t> layers;
    for (size_t i = 0; i < pm.frames.size(); ++i) {
      const PalmFrame& f = pm.frames[i];
      const std::string p = elem("palm.frames", i);
      if (f.side != -1 && f.side != 0 && f.side != 1)
        fail(p + ".side", "must be 1 (thumb side), 0 (fixed middle) or -1 (little side), got " +
                              std::to_string(f.side));
      if (f.side == 0) {
        if (middle_ >= 0)
          fail(p + ".side", "exactly one frame may have side 0 (the fixed middle frame); '" +
                                pm.frames[middle_].name + "' already has it");
        middle_ = static_cast<int>(i);
      }
      if (f.layer < -kMaxLayer || f.layer > kMaxLayer)
        fail(p + ".layer", "must lie in [" + std::to_string(-kMaxLayer) + ", " +
                               std::to_string(kMaxLayer) + "], got " + std::to_string(f.layer));
      auto [it, fresh] = layers.emplace(f.layer, i);
      if (!fresh)
        fail(p + ".layer", "layer " + std::to_string(f.layer) + " is already taken by frame '" +
                               pm.frames[it->second].name + "' (each frame has its own plate)");
      less("abduction_min_deg", f.abduction_min_rad, p + ".abduction_max_deg", f.abduction_max_rad,
           kDeg, false);
      if (f.side == 0 && (f.abduction_min_rad != 0 || f.abduction_max_rad != 0))
        fail(p + ".abduction_max_deg",
             "the fixed middle frame (side 0) does not rotate: its abduction limits must be 0");
    }
    if (middle_ < 0)
      fail("palm.frames", "exactly one frame must have side 0 (the fixed middle frame); none has");
    const PalmFrame& mid = pm.frames[middle_];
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
  }

  // The palm's springs and tendons join adjacent layers outward; every outer frame is opened and
  // closed.
  void palm_springs_and_tendons() {
    const Hand& h = h_;
    const Palm& pm = h.palm;
    const PalmFrame& mid = pm.frames[middle_];
    std::vector<bool> sprung(pm.frames.size(), false), routed(pm.frames.size(), false);
    for (size_t i = 0; i < pm.springs.size(); ++i) {
      const PalmSpring& s = pm.springs[i];
      const std::string p = elem("palm.springs", i);
      const int a = h.frame_index(s.inner), b = h.frame_index(s.outer);
      reference(p + ".inner", s.inner, a, "frame", frame_names_);
      reference(p + ".outer", s.outer, b, "frame", frame_names_);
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
                  frame_names_);
      if (h.frame_index(t.route[0]) != middle_)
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
  }

  // Sensors: names, their finger, the ADC.
  void sensors() {
    const Hand& h = h_;
    // ---- sensors ----
    unique_names("sensors", h.sensors, "sensor");
    for (size_t i = 0; i < h.sensors.size(); ++i) {
      const Sensor& s = h.sensors[i];
      const std::string p = elem("sensors", i);
      reference(p + ".finger", s.finger, h.finger_index(s.finger), "finger", finger_names_);
      const SensorFrontEnd& fe = s.front_end;
      if (fe.adc_bits < 8 || fe.adc_bits > 16)
        fail(p + ".front_end.adc_bits", "must lie in [8, 16], got " + std::to_string(fe.adc_bits));
    }
  }

  // Fingers: references, the compliant base, the servo and sensor, the phalanges.
  void fingers() {
    const Hand& h = h_;
    const Palm& pm = h.palm;
    // ---- fingers ----
    if (h.fingers.empty()) fail("fingers", "at least one finger is required");
    if (h.fingers.size() > kMaxFingers)
      fail(elem("fingers", kMaxFingers), "at most " + std::to_string(kMaxFingers) +
                                             " fingers, got " + std::to_string(h.fingers.size()));
    unique_names("fingers", h.fingers, "finger");
    for (size_t i = 0; i < h.fingers.size(); ++i) {
      const Finger& f = h.fingers[i];
      const std::string p = elem("fingers", i);
      reference(p + ".frame", f.frame, h.frame_index(f.frame), "frame", frame_names_);
      const double n = f.base.axis.norm();
      if (!(std::fabs(n - 1.0) <= 1e-12))
        fail(p + ".base.axis", "must be a unit vector, got norm " + num(n));
      less("min_deg", f.base.min_rad, p + ".base.max_deg", f.base.max_rad, kDeg, true);
      torsion(p + ".base.spring", f.base.spring);
      name(p + ".servo", f.servo);
      reference(p + ".servo", f.servo, h.servo_index(f.servo), "servo", servo_names_);
      if (f.servo == pm.servo)
        fail(p + ".servo", "servo '" + f.servo + "' already drives the palm (palm.servo)");
      if (!f.sensor.empty()) {
        const int s = h.sensor_index(f.sensor);
        reference(p + ".sensor", f.sensor, s, "sensor", sensor_names_);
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
        less("joint_min_deg", ph.joint_min_rad, q + ".joint_max_deg", ph.joint_max_rad, kDeg, true);
        const DorsalSpring& d = ph.dorsal;
        const std::string dp = q + ".dorsal_spring";
        if (!(d.bearing_radius_m < std::min(d.anchor_proximal_m, d.anchor_distal_m)))
          fail(dp + ".bearing_radius_mm",
               "must be smaller than both anchor distances (the spring wraps on the bearing "
               "between its anchors), got " +
                   num(d.bearing_radius_m * 1e3) + " mm");
      }
    }
  }

  // Control limits.
  void limits() const {
    const Hand& h = h_;
    // ---- contact, control, envelope ----
    const Control& c = h.control;
    if (!(c.thumb_force_setpoint_n <= c.max_fingertip_force_n))
      fail("control.thumb_force_setpoint_n", "must not exceed max_fingertip_force_n (" +
                                                 num(c.max_fingertip_force_n) + " N), got " +
                                                 num(c.thumb_force_setpoint_n));
  }

 private:
  const Hand& h_;
  const std::string& file_;
  const LineMap* lines_;
  int middle_ = -1;
  std::vector<std::string> frame_names_, finger_names_, servo_names_, sensor_names_;
};

}  // namespace

void detail::validate_hand_lines(const Hand& hand, const std::string& source_name,
                                 const LineMap* lines) {
  Validator(hand, source_name, lines).run();
}

void validate_hand(const Hand& hand, const std::string& source_name) {
  detail::validate_hand_lines(hand, source_name, nullptr);
}

}  // namespace foldhand::model::inline hand
