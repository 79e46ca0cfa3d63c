// Hand parameters by key path, typed, through the schema's field table (hand_schema.hpp): a path
// is walked over the same records the reader and writer use, a value is checked and converted as
// the reader would check and convert it, and the edited Hand is validated as a struct
// (validate_hand). No YAML text is written or parsed: an optimiser or sweep evaluation costs a
// copy of the hand and one validation. The results equal the former route through the canonical
// file (write, edit the YAML tree, re-read); tests/hand/hand_parameter_equivalence_test.cpp keeps
// them equal.
#include "model/hand/hand_parameter.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "model/hand/hand_schema.hpp"
#include "model/hand/hand_validate.hpp"
#include "model/hand/spring_rate.hpp"
#include "model/io/input_error.hpp"
#include "model/io/number_text.hpp"

namespace foldhand::model::inline hand {
namespace {

using schema::Field;
using schema::Kind;
using schema::Record;

struct Step {
  std::string key;    // mapping key, or empty for a list step
  std::string index;  // list step: a 0-based index or an element's `name`
};

[[noreturn]] void fail(const std::string& source, int line, const std::string& path,
                       const std::string& msg) {
  throw InputError(source, line, path, msg);
}

std::vector<Step> parse_path(const std::string& path, const std::string& source, int line) {
  std::vector<Step> steps;
  size_t i = 0;
  const auto bad = [&](const std::string& why) {
    fail(source, line, path,
         "not a hand-file key path (" + why +
             "); expected e.g. fingers[index].phalanges[0].length_mm");
  };
  if (path.empty()) bad("empty");
  while (i < path.size()) {
    if (path[i] == '[') {
      const size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) bad("unclosed or empty [ ]");
      steps.push_back({"", path.substr(i + 1, close - i - 1)});
      i = close + 1;
      if (i < path.size() && path[i] == '.') ++i;
      continue;
    }
    size_t end = path.find_first_of(".[", i);
    if (end == std::string::npos) end = path.size();
    if (end == i) bad("empty key");
    steps.push_back({path.substr(i, end - i), ""});
    i = end;
    if (i < path.size() && path[i] == '.') {
      ++i;
      if (i == path.size()) bad("ends with '.'");
    }
  }
  return steps;
}

bool is_index(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

bool present(const Field& f, const void* rec) {
  return !f.present || f.present(rec);
}

// What a path leads to. `field` is the leaf (or the list/record the walk stopped on).
struct Target {
  enum class At { kRecord, kList, kVector, kStrings, kLeaf } at = At::kRecord;
  const Record* record = nullptr;  // kRecord: the record; otherwise the record holding `field`
  const Field* field = nullptr;
  void* rec = nullptr;    // the value of `record`
  int element = -1;       // a vector's or string list's element
  bool resolved = false;  // the rate of a spring given by wire geometry
  std::string key;        // the dotted key with list indices as numbers (the reader's form)
};

std::string element_names(const Target& t) {
  std::string out;
  const size_t n = t.at == Target::At::kList     ? t.field->size(t.rec)
                   : t.at == Target::At::kVector ? 3
                                                 : t.field->strings(t.rec)->size();
  const bool named = t.at == Target::At::kList && t.field->record->named();
  for (size_t i = 0; i < n; ++i) {
    if (!out.empty()) out += ", ";
    out += std::to_string(i);
    if (named)
      out += " (" + *t.field->record->field("name")->string(t.field->element(t.rec, i)) + ")";
  }
  return out;
}

// The old file route's messages, walking the canonical file's keys (present fields only).
Target locate(Hand& hand, const std::vector<Step>& steps, const std::string& path,
              const std::string& source, int line) {
  Target t;
  t.record = &schema::hand_record();
  t.rec = &hand;
  std::string walked;
  for (const Step& s : steps) {
    if (!s.key.empty()) {
      if (t.at != Target::At::kRecord)
        fail(source, line, path, "'" + walked + "' is not a mapping");
      const Field* f = t.record->field(s.key);
      bool resolved = false;
      if (f && !present(*f, t.rec) && &s == &steps.back() && s.key == "rate_nmm_per_rad" &&
          static_cast<TorsionSpring*>(t.rec)->geometry)
        resolved = true;  // a spring by wire geometry: its rate is the resolved one
      if (!f || (!present(*f, t.rec) && !resolved)) {
        std::string keys;
        for (const auto& g : t.record->fields)
          if (present(g, t.rec)) keys += (keys.empty() ? "" : ", ") + std::string(g.key);
        fail(source, line, path,
             "no key '" + s.key + "' at '" + (walked.empty() ? "<top>" : walked) +
                 "'; valid keys there: " + keys);
      }
      walked += (walked.empty() ? "" : ".") + s.key;
      t.key += (t.key.empty() ? "" : ".") + s.key;
      t.field = f;
      t.resolved = resolved;
      switch (f->kind) {
        case Kind::kRecord:
          t.rec = f->child(t.rec), t.record = f->record, t.at = Target::At::kRecord;
          break;
        case Kind::kRecordList:
          t.at = Target::At::kList;
          break;
        case Kind::kVector3:
          t.at = Target::At::kVector;
          break;
        case Kind::kStringList:
          t.at = Target::At::kStrings;
          break;
        default:
          t.at = Target::At::kLeaf;
      }
      continue;
    }
    if (t.at != Target::At::kList && t.at != Target::At::kVector && t.at != Target::At::kStrings)
      fail(source, line, path, "'" + walked + "' is not a list");
    const size_t n = t.at == Target::At::kList     ? t.field->size(t.rec)
                     : t.at == Target::At::kVector ? 3
                                                   : t.field->strings(t.rec)->size();
    long found = -1;
    if (is_index(s.index)) {
      // from_chars, not stoul: an index too large for size_t is simply not an element (a
      // 21-digit index threw std::out_of_range through the sweep and optimisation specs; fuzzing).
      size_t k = 0;
      const auto [end, ec] = std::from_chars(s.index.data(), s.index.data() + s.index.size(), k);
      if (ec == std::errc() && end == s.index.data() + s.index.size() && k < n)
        found = static_cast<long>(k);
    } else if (t.at == Target::At::kList && t.field->record->named()) {
      const Field& name = *t.field->record->field("name");
      for (size_t k = 0; k < n && found < 0; ++k)
        if (*name.string(t.field->element(t.rec, k)) == s.index) found = static_cast<long>(k);
    }
    if (found < 0)
      fail(source, line, path,
           "'" + walked + "' has no element '" + s.index + "'; it has: " + element_names(t));
    walked += "[" + s.index + "]";
    t.key += "[" + std::to_string(found) + "]";
    if (t.at == Target::At::kList) {
      t.rec = t.field->element(t.rec, static_cast<size_t>(found));
      t.record = t.field->record;
      t.at = Target::At::kRecord;
    } else {
      t.element = static_cast<int>(found);
      t.at = Target::At::kLeaf;
    }
  }
  if (t.at != Target::At::kLeaf) fail(source, line, path, "does not name a single number");
  return t;
}

// The rate a reader resolves from the spring's geometry as the canonical file writes it.
double resolved_rate_nmm_per_rad(const TorsionSpring& s) {
  TorsionSpringGeometry g = *s.geometry;
  g.wire_diameter_m = 1e-3 * schema::file_value(g.wire_diameter_m, schema::kMm);
  g.outer_diameter_m = 1e-3 * schema::file_value(g.outer_diameter_m, schema::kMm);
  g.total_coils = schema::file_value(g.total_coils, schema::kNone);
  return 1e3 * torsion_rate_nm_per_rad(g);
}

std::string text_of(const Target& t) {
  if (t.field->kind == Kind::kString) return *t.field->string(t.rec);
  if (t.field->kind == Kind::kChoice) return t.field->choices[t.field->choice(t.rec)];
  return (*t.field->strings(t.rec))[static_cast<size_t>(t.element)];
}

double value_of(const Target& t, const std::string& path, const std::string& source, int line) {
  const Field& f = *t.field;
  if (t.resolved) return resolved_rate_nmm_per_rad(*static_cast<const TorsionSpring*>(t.rec));
  switch (f.kind) {
    case Kind::kNumber:
      return schema::file_value(*f.number(t.rec), f.unit);
    case Kind::kVector3:
      return schema::file_value((*f.vector(t.rec))[t.element], f.unit);
    case Kind::kInteger:
      return *f.integer(t.rec);
    case Kind::kVersion:
      return 1;
    default:
      fail(source, line, path, "is '" + text_of(t) + "', not a number");
  }
}

// What the edit leaves to be re-derived, as the reader derives it.
struct Pending {
  std::vector<TorsionSpring*> springs;  // geometry changed: resolve the rate again
  std::vector<std::pair<Eigen::Vector3d*, std::string>> axes;  // normalise, as on reading
};

// Sets one value as the reader would read it at that key; throws the reader's message (the
// caller words it as "the values set … make an invalid hand").
void assign(const Target& t, double v, Pending& pending) {
  const Field& f = *t.field;
  const auto refuse = [&](const std::string& msg) { throw InputError("", 0, t.key, msg); };
  if (f.kind == Kind::kInteger || f.kind == Kind::kVersion) {
    if (v != std::floor(v) || std::fabs(v) > 1e9)
      refuse("expected an integer, got '" + io::number_text(v) + "'");
    if (f.kind == Kind::kVersion) {
      if (v != 1)
        refuse("this foldhand reads hand files of schema_version 1, got " +
               std::to_string(static_cast<int>(v)));
      return;
    }
    *f.integer(t.rec) = static_cast<int>(v);
    return;
  }
  if (f.bound && !f.bound->admits(v))
    refuse(f.bound->expected(f.unit) + ", got " + schema::format_number(v));
  const double si = v * f.unit.to_si;
  if (!std::isfinite(si))
    refuse("'" + io::number_text(v) + "' " + schema::unit_suffix(f.unit) +
           " is out of the double range in SI");
  if (f.kind == Kind::kVector3) {
    Eigen::Vector3d* vec = f.vector(t.rec);
    (*vec)[t.element] = si;
    if (t.record == &schema::base_record())  // reported on the axis, as the reader does
      pending.axes.push_back({vec, t.key.substr(0, t.key.rfind('['))});
    return;
  }
  auto* spring =
      t.record == &schema::torsion_spring_record() ? static_cast<TorsionSpring*>(t.rec) : nullptr;
  if (t.resolved) {
    // A rate set on a spring described by wire geometry replaces the geometry: the file format
    // accepts both only when they agree, and the optimiser works in rates.
    spring->geometry.reset();
    spring->rate_nm_per_rad = si;
    return;
  }
  *f.number(t.rec) = si;
  if (spring && spring->geometry) pending.springs.push_back(spring);
}

void settle(Pending& pending) {
  for (TorsionSpring* s : pending.springs)
    if (s->geometry) s->rate_nm_per_rad = torsion_rate_nm_per_rad(*s->geometry);
  for (auto& [axis, key] : pending.axes) {
    const double norm = axis->norm();
    if (!(norm > 1e-9))
      throw InputError("", 0, key,
                       "the compliant base axis must be a nonzero vector (it is normalised on "
                       "input)");
    if (std::fabs(norm - 1.0) > 1e-12) *axis /= norm;
  }
}

void collect(const Record& rec, void* obj, const std::string& prefix,
             std::vector<std::string>& out) {
  for (const auto& f : rec.fields) {
    if (!present(f, obj)) continue;
    const std::string p = prefix + f.key;
    switch (f.kind) {
      case Kind::kNumber:
      case Kind::kInteger:
      case Kind::kVersion:
        out.push_back(p);
        break;
      case Kind::kVector3:
        for (int i = 0; i < 3; ++i) out.push_back(p + "[" + std::to_string(i) + "]");
        break;
      case Kind::kRecord:
        collect(*f.record, f.child(obj), p + ".", out);
        break;
      case Kind::kRecordList:
        for (size_t i = 0; i < f.size(obj); ++i) {
          void* e = f.element(obj, i);
          const std::string index =
              f.record->named() ? *f.record->field("name")->string(e) : std::to_string(i);
          collect(*f.record, e, p + "[" + index + "].", out);
        }
        break;
      default:
        break;
    }
  }
}

}  // namespace

double get_hand_parameter(const Hand& hand, const std::string& path, const std::string& source,
                          int line) {
  const auto steps = parse_path(path, source, line);
  // The walk hands out mutable accessors; nothing is written through them here.
  const Target t = locate(const_cast<Hand&>(hand), steps, path, source, line);
  return value_of(t, path, source, line);
}

Hand set_hand_parameters(const Hand& hand, const std::vector<HandParameterValue>& values,
                         const std::string& source, int line) {
  Hand out = hand;
  std::string paths;
  for (const auto& v : values) paths += (paths.empty() ? "" : ", ") + v.path;
  const auto invalid = [&](const InputError& e) {
    // The key that became invalid, and the reader's or validator's message without its position.
    std::string what = e.what();
    const std::string mark = "'" + e.key() + "': ";
    const size_t at = e.key().empty() ? std::string::npos : what.find(mark);
    if (at != std::string::npos) what = what.substr(at + mark.size());
    return InputError(source, line, e.key(),
                      std::string("the values set (") + paths + ") make an invalid hand: " + what);
  };
  Pending pending;
  for (const auto& v : values) {
    if (!std::isfinite(v.value)) fail(source, line, v.path, "value is not a finite number");
    const Target t = locate(out, parse_path(v.path, source, line), v.path, source, line);
    value_of(t, v.path, source, line);  // the key must hold a number already
    try {
      assign(t, v.value, pending);
    } catch (const InputError& e) {
      throw invalid(e);
    }
  }
  try {
    settle(pending);
    validate_hand(out, source);
  } catch (const InputError& e) {
    throw invalid(e);
  }
  return out;
}

bool parameter_moves_palm(const std::string& path) {
  const std::string top = path.substr(0, path.find_first_of(".["));
  return top == "palm" || top == "servos";
}

std::vector<std::string> list_hand_parameters(const Hand& hand) {
  std::vector<std::string> out;
  collect(schema::hand_record(), const_cast<Hand*>(&hand), "", out);
  return out;
}

}  // namespace foldhand::model::inline hand
