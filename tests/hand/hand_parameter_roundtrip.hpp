#pragma once
// The hand-parameter editor as it was before the typed setter (main 1736c2a,
// model/hand/hand_parameter.cpp): every get/set goes through the canonical YAML text (write, edit
// the yaml-cpp tree, emit, parse_hand_yaml). Kept here, unchanged apart from names, as the
// reference the typed setter is compared with (hand_parameter_equivalence_test.cpp) and the
// "before" of bench/bench_hand_parameter.cpp.
#include "model/hand/hand_parameter.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>

#include "model/hand/hand_yaml.hpp"
#include "model/hand/spring_rate.hpp"
#include "model/io/input_error.hpp"
#include "model/io/number_text.hpp"

namespace foldhand::testing::roundtrip {
using namespace foldhand::model;
namespace detail {

struct Step {
  std::string key;    // mapping key, or empty for a list step
  std::string index;  // list step: a 0-based index or an element's `name`
};

[[noreturn]] inline void fail(const std::string& source, int line, const std::string& path,
                              const std::string& msg) {
  throw InputError(source, line, path, msg);
}

inline std::vector<Step> parse_path(const std::string& path, const std::string& source, int line) {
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

inline bool is_index(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

inline std::string keys_of(const YAML::Node& map) {
  std::string out;
  for (const auto& kv : map) {
    if (!out.empty()) out += ", ";
    out += kv.first.as<std::string>();
  }
  return out;
}

inline std::string names_of(const YAML::Node& seq) {
  std::string out;
  for (size_t i = 0; i < seq.size(); ++i) {
    if (!out.empty()) out += ", ";
    out += std::to_string(i);
    if (seq[i].IsMap() && seq[i]["name"]) out += " (" + seq[i]["name"].as<std::string>() + ")";
  }
  return out;
}

inline double as_number(const YAML::Node& n, const std::string& path, const std::string& source,
                        int line);
using io::number_text;

inline double geometry_rate_nmm_per_rad(const YAML::Node& spring, const std::string& path,
                                        const std::string& source, int line) {
  TorsionSpringGeometry g;
  g.wire_diameter_m = 1e-3 * as_number(spring["wire_diameter_mm"], path, source, line);
  g.outer_diameter_m = 1e-3 * as_number(spring["outer_diameter_mm"], path, source, line);
  g.total_coils = as_number(spring["total_coils"], path, source, line);
  g.material = spring["material"] && spring["material"].as<std::string>() == "stainless_302"
                   ? WireMaterial::kStainless302
                   : WireMaterial::kMusicWire;
  return 1e3 * torsion_rate_nm_per_rad(g);
}

// Walks `steps` from `root`; returns the parent node of the last step and the last step itself
// resolved to a node. yaml-cpp nodes are handles, so assigning to the result edits the tree.
struct Located {
  YAML::Node parent;
  YAML::Node node;
};

inline Located locate(YAML::Node root, const std::vector<Step>& steps, const std::string& path,
                      const std::string& source, int line) {
  // yaml-cpp: `node = other` assigns *into* the referenced node; reset() rebinds the handle.
  YAML::Node cur, parent;
  cur.reset(root);
  std::string walked;
  for (const Step& s : steps) {
    parent.reset(cur);
    if (!s.key.empty()) {
      if (!cur.IsMap()) fail(source, line, path, "'" + walked + "' is not a mapping");
      if (!cur[s.key] && &s == &steps.back() && s.key == "rate_nmm_per_rad" &&
          cur["wire_diameter_mm"]) {
        // A spring by wire geometry: its rate is the resolved one (spring_rate.hpp).
        cur[s.key] = number_text(geometry_rate_nmm_per_rad(cur, path, source, line));
      }
      if (!cur[s.key]) {
        fail(source, line, path,
             "no key '" + s.key + "' at '" + (walked.empty() ? "<top>" : walked) +
                 "'; valid keys there: " + keys_of(cur));
      }
      cur.reset(cur[s.key]);
      walked += (walked.empty() ? "" : ".") + s.key;
    } else {
      if (!cur.IsSequence()) fail(source, line, path, "'" + walked + "' is not a list");
      YAML::Node found;
      bool ok = false;
      if (is_index(s.index)) {
        const size_t k = std::stoul(s.index);
        if (k < cur.size()) found.reset(cur[k]), ok = true;
      } else {
        for (size_t k = 0; k < cur.size() && !ok; ++k)
          if (cur[k].IsMap() && cur[k]["name"] && cur[k]["name"].as<std::string>() == s.index)
            found.reset(cur[k]), ok = true;
      }
      if (!ok) {
        fail(source, line, path,
             "'" + walked + "' has no element '" + s.index + "'; it has: " + names_of(cur));
      }
      cur.reset(found);
      walked += "[" + s.index + "]";
    }
  }
  if (!cur.IsScalar()) fail(source, line, path, "does not name a single number");
  return {parent, cur};
}

inline double as_number(const YAML::Node& n, const std::string& path, const std::string& source,
                        int line) {
  const std::string text = n.as<std::string>();
  double v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size())
    fail(source, line, path, "is '" + text + "', not a number");
  return v;
}

inline void collect(const YAML::Node& n, const std::string& prefix, std::vector<std::string>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n)
      collect(kv.second, prefix + (prefix.empty() ? "" : ".") + kv.first.as<std::string>(), out);
  } else if (n.IsSequence()) {
    for (size_t k = 0; k < n.size(); ++k) {
      const bool named = n[k].IsMap() && n[k]["name"];
      collect(n[k],
              prefix + "[" + (named ? n[k]["name"].as<std::string>() : std::to_string(k)) + "]",
              out);
    }
  } else if (n.IsScalar()) {
    double v;
    const std::string t = n.as<std::string>();
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (r.ec == std::errc() && r.ptr == t.data() + t.size()) out.push_back(prefix);
  }
}

}  // namespace detail
using namespace detail;

inline double get_hand_parameter(const Hand& hand, const std::string& path,
                                 const std::string& source = "<hand>", int line = 0) {
  const auto steps = parse_path(path, source, line);
  YAML::Node root = YAML::Load(hand_to_yaml(hand));
  return as_number(locate(root, steps, path, source, line).node, path, source, line);
}

inline Hand set_hand_parameters(const Hand& hand, const std::vector<HandParameterValue>& values,
                                const std::string& source = "<hand>", int line = 0) {
  YAML::Node root = YAML::Load(hand_to_yaml(hand));
  for (const auto& v : values) {
    if (!std::isfinite(v.value)) fail(source, line, v.path, "value is not a finite number");
    const auto steps = parse_path(v.path, source, line);
    Located at = locate(root, steps, v.path, source, line);
    as_number(at.node, v.path, source, line);  // the key must hold a number already
    at.node = number_text(v.value);
    // A rate set on a spring described by wire geometry replaces the geometry: the file format
    // accepts both only when they agree, and the optimiser works in rates.
    if (steps.back().key == "rate_nmm_per_rad" && at.parent.IsMap() &&
        at.parent["wire_diameter_mm"]) {
      for (const char* k : {"wire_diameter_mm", "outer_diameter_mm", "total_coils",
                            "free_leg_angle_deg", "material"})
        at.parent.remove(k);
    }
  }
  YAML::Emitter em;
  em << root;
  try {
    return parse_hand_yaml(em.c_str(), source);
  } catch (const InputError& e) {
    std::string paths;
    for (const auto& v : values) paths += (paths.empty() ? "" : ", ") + v.path;
    // The re-read names the key that became invalid; say which values caused it.
    // The re-read's own position (a line of the internal canonical text) means nothing to the
    // user: keep its key and message only.
    std::string what = e.what();
    const std::string mark = "'" + e.key() + "': ";
    const size_t at = e.key().empty() ? std::string::npos : what.find(mark);
    if (at != std::string::npos) what = what.substr(at + mark.size());
    throw InputError(source, line, e.key(),
                     std::string("the values set (") + paths + ") make an invalid hand: " + what);
  }
}

inline std::vector<std::string> list_hand_parameters(const Hand& hand) {
  std::vector<std::string> out;
  collect(YAML::Load(hand_to_yaml(hand)), "", out);
  return out;
}

}  // namespace foldhand::testing::roundtrip
