// Writing the hand file canonically, driven by the schema (hand_schema.hpp): fixed key order,
// every value present (defaults included), numbers in the shortest form that parses back to the
// same SI double (schema::file_value), so reading and writing are exact inverses on written files.
// The tree is built as ordered JSON (keys beginning with '#' are comments) and emitted as YAML;
// `hand show --json` strips the comments.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>

#include "model/hand/hand_schema.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/io/sha256.hpp"

namespace foldhand::model::inline hand {
namespace {

using Json = nlohmann::ordered_json;
using schema::Field;
using schema::file_value;
using schema::format_number;
using schema::Kind;
using schema::Record;

Json number(double si, const schema::Unit& u) {
  return file_value(si, u) + 0.0;  // + 0.0 folds −0
}

// The record as an ordered tree in file units.
Json tree(const Record& rec, const void* obj) {
  void* r = const_cast<void*>(obj);  // accessors are shared with the setter; nothing is written
  Json j = Json::object();
  for (const auto& f : rec.fields) {
    if (f.comment) {
      const std::string c = f.comment(obj);
      if (!c.empty()) j[std::string("#") + f.key] = c;
    }
    if (f.present && !f.present(obj)) continue;
    switch (f.kind) {
      case Kind::kVersion:
        j[f.key] = 1;
        break;
      case Kind::kNumber:
        j[f.key] = number(*f.number(r), f.unit);
        break;
      case Kind::kInteger:
        j[f.key] = *f.integer(r);
        break;
      case Kind::kString:
        j[f.key] = *f.string(r);
        break;
      case Kind::kChoice:
        j[f.key] = f.choices[static_cast<size_t>(f.choice(obj))];
        break;
      case Kind::kVector3: {
        Json a = Json::array();
        for (int i = 0; i < 3; ++i) a.push_back(number((*f.vector(r))[i], f.unit));
        j[f.key] = a;
        break;
      }
      case Kind::kRecord:
        j[f.key] = tree(*f.record, f.child(r));
        break;
      case Kind::kRecordList: {
        Json a = Json::array();
        for (size_t i = 0; i < f.size(obj); ++i) a.push_back(tree(*f.record, f.element(r, i)));
        j[f.key] = a;
        break;
      }
      case Kind::kStringList: {
        Json a = Json::array();
        for (const auto& s : *f.strings(r)) a.push_back(s);
        j[f.key] = a;
        break;
      }
    }
  }
  return j;
}

Json hand_tree(const Hand& h) {
  return tree(schema::hand_record(), &h);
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

}  // namespace foldhand::model::inline hand
