// Reading the hand file strictly, driven by the schema (hand_schema.hpp): every mapping is an
// io::YamlMap (unknown and repeated keys refused, the nearest key suggested), every number is
// checked for type, finiteness and its plausibility bound in the file's own unit before it is
// converted to SI, and the assembled Hand is validated (hand_validate.cpp); each error carries the
// YAML line and the dotted key path.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "model/hand/hand_internal.hpp"
#include "model/hand/hand_schema.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/hand/spring_rate.hpp"
#include "model/io/atomic_file.hpp"
#include "model/io/input_error.hpp"
#include "model/io/utf8.hpp"
#include "model/io/yaml_map.hpp"
#include "model/util/nearest_word.hpp"

namespace foldhand::model::inline hand {
namespace {

using detail::LineMap;
using schema::Field;
using schema::Kind;
using schema::Record;
using schema::Unit;

std::string child(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
std::string elem(const std::string& path, size_t i) {
  return path + "[" + std::to_string(i) + "]";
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

// A mapping of the hand file: io::YamlMap plus the hand's units and plausibility bounds, and
// every key's line recorded for the validator.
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
                  (n.IsSequence() ? std::to_string(n.size()) + " entries" : io::yaml_kind(n)));
    Eigen::Vector3d v;
    for (size_t i = 0; i < 3; ++i) {
      const int l = io::yaml_line(n[i]) > 0 ? io::yaml_line(n[i]) : line_of_key(key);
      r_.lines[elem(p, i)] = l;
      v[static_cast<int>(i)] = to_number(n[i], elem(p, i), l, u);
    }
    return v;
  }
  // A number in the key's file unit, checked against its plausibility bound before any
  // conversion can overflow or hide it, returned in SI.
  double to_number(const YAML::Node& n, const std::string& p, int line, const Unit& u) const {
    const double x = io::yaml_number(n, r_.file(), line, p, u.name);
    if (const schema::Bound* b = schema::bound_of(p)) {
      if (!b->admits(x)) r_.fail(line, p, b->expected(u) + ", got " + schema::format_number(x));
    }
    const double si = x * u.to_si;
    if (!std::isfinite(si))
      r_.fail(
          line, p,
          "'" + n.Scalar() + "' " + schema::unit_suffix(u) + " is out of the double range in SI");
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
    const int l = io::yaml_line(seq[i]) > 0 ? io::yaml_line(seq[i]) : m.line_of_key(key);
    m.reader().lines[elem(p, i)] = l;
    f(seq[i], elem(p, i), l, i);
  }
}

void read_record(Reader& r, const Record& rec, void* obj, const YAML::Node& n,
                 const std::string& path, int hint);

// A torsion spring: by rate or by wire geometry (then the rate is resolved from it, and a rate
// given as well must agree within 1 %).
void read_torsion(const MapView& m, TorsionSpring& s) {
  Reader& r = m.reader();
  const std::string& path = m.path();
  s.unloaded_angle_rad = m.number("unloaded_angle_deg", schema::kDeg);
  const bool any_geometry = m.has("wire_diameter_mm") || m.has("outer_diameter_mm") ||
                            m.has("total_coils") || m.has("free_leg_angle_deg") ||
                            m.has("material");
  if (!any_geometry && !m.has("rate_nmm_per_rad"))
    r.fail(m.line(), path,
           "give the spring either by rate (rate_nmm_per_rad) or by wire geometry "
           "(wire_diameter_mm, outer_diameter_mm, total_coils, free_leg_angle_deg, material)");
  if (!any_geometry) {
    s.rate_nm_per_rad = m.number("rate_nmm_per_rad", schema::kNmmPerRad);
    return;
  }
  TorsionSpringGeometry g;
  g.wire_diameter_m = m.number("wire_diameter_mm", schema::kMm);
  g.outer_diameter_m = m.number("outer_diameter_mm", schema::kMm);
  g.total_coils = m.number("total_coils", schema::kNone);
  g.free_leg_angle_rad = m.number("free_leg_angle_deg", schema::kDeg);
  const Field& material = *schema::torsion_spring_record().field("material");
  const std::string mat = m.string_or("material", material.default_text);
  const auto it = std::find(material.choices.begin(), material.choices.end(), mat);
  if (it == material.choices.end())
    r.fail(m.line_of_key("material"), child(path, "material"),
           "unknown wire material '" + io::utf8_printable(mat) + "'; did you mean '" +
               util::nearest(mat, material.choices) +
               "'? (one of: " + util::join_list(material.choices) + ")");
  s.geometry = g;
  material.set_choice(&s, static_cast<int>(it - material.choices.begin()));
  s.rate_nm_per_rad = torsion_rate_nm_per_rad(*s.geometry);
  const bool geometry_sane =
      g.wire_diameter_m > 0 && g.outer_diameter_m > 2 * g.wire_diameter_m && g.total_coils > 0;
  if (m.has("rate_nmm_per_rad") && geometry_sane) {
    const double given = m.number("rate_nmm_per_rad", schema::kNmmPerRad);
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
}

// The compliant base axis is normalised on reading (only when not already unit, so a written unit
// axis reads back bit for bit).
void normalise_axis(const MapView& m, Eigen::Vector3d& axis) {
  const double norm = axis.norm();
  if (!(norm > 1e-9))
    m.reader().fail(m.line_of_key("axis"), child(m.path(), "axis"),
                    "the compliant base axis must be a nonzero vector (it is normalised on input)");
  if (std::fabs(norm - 1.0) > 1e-12) axis /= norm;
}

// A fixed palm (only the side-0 frame) without a palm servo has no fan mechanism: l1, d, b and
// the pulley then mean nothing and may be left out (0 = not given). They are read after the
// frames for that reason; a missing palm servo of a moving palm is reported by validate_hand.
bool is_palm_dimension(const Record& rec, const Field& f) {
  return &rec == &schema::palm_record() && f.kind == Kind::kNumber;
}

void read_field(const MapView& m, const Record& rec, const Field& f, void* obj) {
  Reader& r = m.reader();
  const std::string key = f.key;
  switch (f.kind) {
    case Kind::kVersion:
      if (m.has(key)) {
        const int v = m.integer(key);
        if (v != 1)
          r.fail(m.line_of_key(key), child(m.path(), key),
                 "this foldhand reads hand files of schema_version 1, got " + std::to_string(v));
      }
      break;
    case Kind::kNumber:
      *f.number(obj) = f.default_value ? m.number_or(key, f.unit, *f.default_value * f.unit.to_si)
                                       : m.number(key, f.unit);
      break;
    case Kind::kInteger:
      *f.integer(obj) =
          f.default_value ? m.integer_or(key, static_cast<int>(*f.default_value)) : m.integer(key);
      break;
    case Kind::kString:
      *f.string(obj) = f.default_text ? m.string_or(key, f.default_text) : m.string(key);
      break;
    case Kind::kVector3:
      *f.vector(obj) = m.vector3(key, f.unit);
      if (&rec == &schema::base_record() && key == "axis") normalise_axis(m, *f.vector(obj));
      break;
    case Kind::kRecord:
      read_record(r, *f.record, f.child(obj), m.need(key, "a mapping"), child(m.path(), key),
                  m.line_of_key(key));
      break;
    case Kind::kRecordList:
      if (f.default_value && !m.has(key)) break;
      f.resize(obj, m.sequence(key, std::string(f.record->name) + " mappings").size());
      for_each_elem(m, key, std::string(f.record->name) + " mappings",
                    [&](const YAML::Node& e, const std::string& p, int l, size_t i) {
                      read_record(r, *f.record, f.element(obj, i), e, p, l);
                    });
      break;
    case Kind::kStringList:
      for_each_elem(m, key, "frame names",
                    [&](const YAML::Node& e, const std::string& p, int l, size_t) {
                      f.strings(obj)->push_back(m.to_string(e, p, l));
                    });
      break;
    case Kind::kChoice:  // only in a torsion spring, read by read_torsion
      break;
  }
}

void read_record(Reader& r, const Record& rec, void* obj, const YAML::Node& n,
                 const std::string& path, int hint) {
  const MapView m(r, n, path, rec.keys(), hint);
  if (&rec == &schema::torsion_spring_record()) {
    read_torsion(m, *static_cast<TorsionSpring*>(obj));
    return;
  }
  for (const auto& f : rec.fields)
    if (!is_palm_dimension(rec, f)) read_field(m, rec, f, obj);
  if (&rec != &schema::palm_record()) return;
  const Palm& p = *static_cast<const Palm*>(obj);
  const bool optional = schema::fixed_palm_without_servo(p);
  for (const auto& f : rec.fields)
    if (is_palm_dimension(rec, f))
      *f.number(obj) = optional ? m.number_or(f.key, f.unit, 0.0) : m.number(f.key, f.unit);
}

}  // namespace

Hand parse_hand_yaml(const std::string& text, const std::string& source_name) {
  Reader r(source_name);
  const YAML::Node root = io::load_yaml(text, source_name, "YAML syntax error: ");
  if (!root.IsDefined() || root.IsNull())
    r.fail(0, "", "empty hand file (expected a mapping with name, palm, fingers, servos, ...)");
  if (!root.IsMap())
    r.fail(io::yaml_line(root), "",
           "expected a mapping at the top level, got " + io::yaml_kind(root));
  Hand h;
  try {
    read_record(r, schema::hand_record(), &h, root, "", 1);
  } catch (const YAML::Exception& e) {  // defensive: yaml-cpp accessors should not throw here
    r.fail(e.mark.line + 1, "", std::string("malformed YAML: ") + e.what());
  }
  detail::validate_hand_lines(h, source_name, &r.lines);
  return h;
}

Hand load_hand_file(const std::string& path) {
  return parse_hand_yaml(io::read_file(path), path);
}

}  // namespace foldhand::model::inline hand
