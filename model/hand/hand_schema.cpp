// The hand file's field table (see hand_schema.hpp). Order of the fields is the canonical order
// of the file; bounds are in the key's own unit (hand-file.md, "Plausibility bounds", is generated
// from them by bounds_markdown()).
#include "model/hand/hand_schema.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

namespace foldhand::model::inline hand::schema {

std::string unit_suffix(const Unit& u) {
  return u.name[0] ? std::string(" ") + u.name : "";
}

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

// Among doubles f near v/to_si, take those whose f·to_si is the nearest achievable SI value t to
// v, and of those the one with the shortest text (ties: the smaller). Reading it back gives
// exactly t, and t maps to the same text again, so the canonical file is a fixed point of
// write∘read; t = v whenever v is reachable from a file value (always for values that came from a
// file or from default_hand()).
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

bool Bound::admits(double x) const {
  if (!std::isfinite(x)) return false;
  const double a = either_sign ? std::fabs(x) : x;
  return a >= lo && a <= hi;
}

std::string Bound::expected(const Unit& u) const {
  const std::string range = format_number(lo) + "…" + format_number(hi) + unit_suffix(u);
  return either_sign ? "expected ±" + range + " (either sign, not 0)" : "expected " + range;
}

const Field* Record::field(const std::string& key) const {
  for (const auto& f : fields)
    if (key == f.key) return &f;
  return nullptr;
}

std::vector<std::string> Record::keys() const {
  std::vector<std::string> out;
  for (const auto& f : fields) out.push_back(f.key);
  return out;
}

bool Record::named() const {
  const Field* f = field("name");
  return f && f->kind == Kind::kString;
}

bool fixed_palm_without_servo(const Palm& p) {
  const bool moves =
      std::any_of(p.frames.begin(), p.frames.end(), [](const PalmFrame& f) { return f.side != 0; });
  return !moves && p.servo.empty();
}

namespace {

// Every leaf field by key pattern ("fingers[].mount.position_mm[]" for a vector's elements).
void index_fields(const Record& r, const std::string& prefix,
                  std::map<std::string, const Field*>& out) {
  for (const auto& f : r.fields) {
    const std::string p = prefix + f.key;
    switch (f.kind) {
      case Kind::kRecord:
        index_fields(*f.record, p + ".", out);
        break;
      case Kind::kRecordList:
        index_fields(*f.record, p + "[].", out);
        break;
      case Kind::kVector3:
        out[p + "[]"] = &f;
        break;
      default:
        out[p] = &f;
    }
  }
}

const std::map<std::string, const Field*>& field_index() {
  static const std::map<std::string, const Field*> index = [] {
    std::map<std::string, const Field*> m;
    index_fields(hand_record(), "", m);
    return m;
  }();
  return index;
}

// Bounds as hand-file.md writes them: plain decimals, no exponent.
std::string md_number(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::fixed);
  return std::string(buf, r.ptr);
}

void bound_rows(const Record& r, const std::string& prefix, std::set<const Record*>& seen,
                std::map<const Record*, std::string>& first_at, std::string& out) {
  const bool again = seen.count(&r) > 0;
  if (!again) seen.insert(&r), first_at[&r] = prefix;
  bool first_row = true;
  for (const auto& f : r.fields) {
    std::string p = prefix + f.key;
    if (f.kind == Kind::kRecord) {
      bound_rows(*f.record, p + ".", seen, first_at, out);
      continue;
    }
    if (f.kind == Kind::kRecordList) {
      bound_rows(*f.record, p + "[].", seen, first_at, out);
      continue;
    }
    if (!f.bound) continue;
    if (f.kind == Kind::kVector3) p += "[]";
    const std::string pm = f.bound->either_sign ? "±" : "";
    std::string why = f.why;
    if (again) {
      std::string at = first_at[&r];
      if (!at.empty() && at.back() == '.') at.pop_back();
      why = first_row ? "as for `" + at + "`" : "";
    }
    out += "| `" + p + "` | " + pm + md_number(f.bound->lo) + " | " + pm + md_number(f.bound->hi) +
           " | " + (f.unit.name[0] ? f.unit.name : "—") + " | " + why + " |\n";
    first_row = false;
  }
}

}  // namespace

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

const Field* field_of(const std::string& path) {
  const auto& m = field_index();
  const auto it = m.find(key_pattern(path));
  return it == m.end() ? nullptr : it->second;
}

const Bound* bound_of(const std::string& path) {
  const Field* f = field_of(path);
  return f && f->bound ? &*f->bound : nullptr;
}

std::string bounds_markdown() {
  std::string out =
      "| key | min | max | unit | why these ends |\n"
      "|---|---|---|---|---|\n";
  std::set<const Record*> seen;
  std::map<const Record*, std::string> first_at;
  bound_rows(hand_record(), "", seen, first_at, out);
  return out;
}

}  // namespace foldhand::model::inline hand::schema
