#pragma once
// The hand file's schema, written once: for every key its kind, unit, place in the Hand struct,
// default, plausibility bound and meaning. The reader (hand_read.cpp), the validator's bounds
// (hand_validate.cpp), the canonical writer (hand_write.cpp), the key lists and "did you mean"
// hints, typed get/set by key path (hand_parameter.cpp) and hand-file.md's bounds table
// (bounds_markdown; a test keeps the document equal to it) are all derived from this table.
//
// A Record is one mapping of the file (a phalanx, a servo, the palm, …); a Field one of its keys.
// Fields reach into the value type through type-erased accessors (`void*` is the record's own
// value type, e.g. Phalanx*), so one walker serves every record.
#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "model/hand/hand.hpp"
#include "model/util/angle.hpp"

namespace foldhand::model::inline hand::schema {

// The file value times `to_si` is the SI value. The factors are the ones default_hand()
// multiplies by, so the default's values are reproduced exactly.
struct Unit {
  double to_si;
  const char* name;  // for messages and hand-file.md ("" for none)
};
inline constexpr Unit kMm{1e-3, "mm"};
inline constexpr Unit kDeg{util::kDeg, "deg"};  // the one π/180 (model/util/angle.hpp)
inline constexpr Unit kNmmPerRad{1e-3, "N·mm/rad"};
inline constexpr Unit kNPerMm{1e3, "N/mm"};
inline constexpr Unit kNmm{1e-3, "N·mm"};
inline constexpr Unit kMs{1e-3, "ms"};
inline constexpr Unit kUs{1.0, "µs"};
inline constexpr Unit kN{1.0, "N"};
inline constexpr Unit kV{1.0, "V"};
inline constexpr Unit kOhm{1.0, "Ω"};
inline constexpr Unit kDegPerN{1.0, "deg/N"};
inline constexpr Unit kDegSPerN{1.0, "deg·s/N"};
inline constexpr Unit kPlainDeg{1.0, "deg"};  // Control stores degrees as degrees
inline constexpr Unit kNone{1.0, ""};

std::string unit_suffix(const Unit& u);  // " mm", or "" for none

// Shortest round-trip text of a double, fixed notation unless that is much longer.
std::string format_number(double x);

// The file value to write for SI value v: the shortest text whose value times to_si is the SI
// double nearest v (see hand_schema.cpp). Reading it back gives that double exactly, so the
// canonical file is a fixed point of write∘read.
double file_value(double v, const Unit& u);

// A plausibility bound, in the FILE's unit of its key (hand-file.md, "Plausibility bounds").
struct Bound {
  double lo, hi;
  bool either_sign = false;  // |x| in [lo, hi], for a value whose sign carries meaning (v_ref)
  bool admits(double x) const;
  std::string expected(const Unit& u) const;  // "expected 1…500 mm"
};

enum class Kind {
  kNumber,      // double, in `unit`
  kInteger,     // int
  kString,      // std::string
  kChoice,      // an enumeration written as one of `choices` (the wire material)
  kVector3,     // three numbers in `unit`
  kRecord,      // a nested mapping
  kRecordList,  // a list of mappings
  kStringList,  // a list of strings (a tendon route)
  kVersion,     // schema_version: an integer that must be 1
};

struct Record;

struct Field {
  const char* key = "";
  Kind kind = Kind::kNumber;
  Unit unit = kNone;
  std::optional<double> default_value;  // file unit (integers too); a list: optional, default []
  const char* default_text = nullptr;   // a string's default ("" for an optional name)
  std::optional<Bound> bound;           // numbers and vector elements
  const char* doc = "";                 // what the key means (hand-file.md)
  const char* why = "";                 // why the bound's ends (hand-file.md's bounds table)

  // Accessors; `rec` points at the record's value type. Only those of `kind` are set.
  double* (*number)(void* rec) = nullptr;
  int* (*integer)(void* rec) = nullptr;
  std::string* (*string)(void* rec) = nullptr;
  Eigen::Vector3d* (*vector)(void* rec) = nullptr;
  std::vector<std::string>* (*strings)(void* rec) = nullptr;
  void* (*child)(void* rec) = nullptr;  // kRecord
  // kRecordList
  std::size_t (*size)(const void* rec) = nullptr;
  void* (*element)(void* rec, std::size_t i) = nullptr;
  void (*resize)(void* rec, std::size_t n) = nullptr;
  // kChoice: the value's index in `choices` and its setter.
  std::vector<std::string> choices;
  int (*choice)(const void* rec) = nullptr;
  void (*set_choice)(void* rec, int index) = nullptr;
  const Record* record = nullptr;  // kRecord, kRecordList

  // Whether the canonical file writes the key for this value (nullptr: always). Absent keys are
  // not addressable by path either.
  bool (*present)(const void* rec) = nullptr;
  // A comment line the writer puts before the key ("" for none); given whether or not the key
  // itself is written.
  std::string (*comment)(const void* rec) = nullptr;
};

struct Record {
  const char* name;  // for messages: "phalanx", "servo"
  std::vector<Field> fields;
  const Field* field(const std::string& key) const;  // nullptr when not a key of the record
  std::vector<std::string> keys() const;             // in canonical order
  bool named() const;  // elements are addressable by their `name` (a kString field "name")
};

// The top-level record (its value type is Hand) and the ones the reader treats specially.
const Record& hand_record();
const Record& torsion_spring_record();
const Record& palm_record();
const Record& base_record();

// Whether the fixed palm leaves its fan mechanism out: only the side-0 frame and no palm servo
// (hand-file.md, "Fixed palm"). Its l1, d, b and pulley then read 0 as "not given".
bool fixed_palm_without_servo(const Palm& p);

// "fingers[2].phalanges[0].length_mm" -> "fingers[].phalanges[].length_mm".
std::string key_pattern(const std::string& path);

// The number field a dotted path (indices allowed, in any form) names, or nullptr.
const Field* field_of(const std::string& path);

// The bound and unit of a number key (nullptr when it has no bound).
const Bound* bound_of(const std::string& path);

// The "Plausibility bounds" table of hand-file.md: its header and one row per bounded number key,
// in schema order.
std::string bounds_markdown();

}  // namespace foldhand::model::inline hand::schema
