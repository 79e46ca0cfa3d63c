#pragma once
// The one strict YAML mapping reader of foldhand's input files (hand files, optimisation specs,
// sweep specs, benchmark object files). yaml-cpp accepts what a designer did not mean: a key
// written twice (it keeps both and `node[key]` returns the first), a misspelt key (silently
// ignored), a quoted number (a string that `as<double>` converts). This reader refuses each with
// InputError(file, line, dotted.key, message):
//  - a key outside the schema: "unknown key 'x'; did you mean 'y'?" (the valid keys listed when
//    the nearest is far);
//  - a key written twice: "duplicate key 'x' (written twice; first at line N)" — refused, in
//    every file kind;
//  - a value of the wrong type: "expected a number in mm, got 'fourteen'", quoted numbers and
//    non-finite numbers included;
//  - text that is not well-formed UTF-8 (model/io/utf8.hpp), on request (`text`).
// Keys and echoed values are shown with bad bytes as \xNN.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <vector>

#include "model/io/namespace_alias.hpp"

namespace foldhand::model::io {

// 1-based line of a node; 0 when yaml-cpp has no mark (a node built in code, a missing key).
int yaml_line(const YAML::Node& n);

// What a node is, for "expected …, got <kind>": "a mapping", "a sequence", "nothing (null)" or the
// scalar quoted ('…', escaped).
std::string yaml_kind(const YAML::Node& n);

// "unknown key 'x'; did you mean 'y'?" plus " (valid keys here: …)" when y is more than 3 edits
// away.
std::string unknown_key_message(const std::string& key, const std::vector<std::string>& keys);

// Parses a whole document; a syntax error is InputError(file, line, "", prefix + yaml-cpp's
// message).
YAML::Node load_yaml(const std::string& text, const std::string& file,
                     const std::string& prefix = "not valid YAML: ");

// Scalars, strictly: a plain (unquoted) YAML number that std::from_chars reads entirely, finite
// (`.inf`, `.nan`, `1e999` refused). `unit` ("mm", "") only words the message.
double yaml_number(const YAML::Node& n, const std::string& file, int line, const std::string& key,
                   const std::string& unit = "");
// An integer in [-1e9, 1e9] ("expected an integer, got '1.5'").
int yaml_integer(const YAML::Node& n, const std::string& file, int line, const std::string& key);
// A whole number ≥ min_value ("expected a whole number ≥ 1, got '2.5'").
std::uint64_t yaml_count(const YAML::Node& n, const std::string& file, int line,
                         const std::string& key, std::uint64_t min_value);
// Any scalar's text (quoted or not).
std::string yaml_string(const YAML::Node& n, const std::string& file, int line,
                        const std::string& key);

class YamlMap {
 public:
  struct Entry {
    std::string key;
    YAML::Node node;
    int line;  // of the value; of the key when the value is null or has no mark
  };

  // Checks `node` on construction: a mapping (else "expected <expected>, got …"), plain scalar
  // keys, each in `keys`, none twice. `path` is the dotted key of the mapping ("" at the top);
  // `line_hint` the line to report when the node has none (a missing mapping's parent line).
  YamlMap(const YAML::Node& node, std::string file, std::string path, std::vector<std::string> keys,
          int line_hint = 0, const std::string& expected = "a mapping (key: value lines)");

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  int line() const { return line_; }
  const std::vector<Entry>& entries() const { return entries_; }
  // The dotted key of a child: "control" + "kp_deg_per_n" → "control.kp_deg_per_n".
  std::string key(const std::string& k) const;

  bool has(const std::string& k) const { return find(k) != nullptr; }
  // The value, or an undefined node when absent.
  YAML::Node get(const std::string& k) const;
  // The value's line, or the mapping's when absent.
  int line_of(const std::string& k) const;

  // A required key, present and not null ("missing required key (expected …)").
  const YAML::Node& need(const std::string& k, const std::string& expected) const;

  double number(const std::string& k, const std::string& unit = "") const;
  double number_or(const std::string& k, double fallback, const std::string& unit = "") const;
  int integer(const std::string& k) const;
  int integer_or(const std::string& k, int fallback) const;
  std::uint64_t count(const std::string& k, std::uint64_t min_value) const;
  std::uint64_t count_or(const std::string& k, std::uint64_t fallback,
                         std::uint64_t min_value) const;
  bool boolean_or(const std::string& k, bool fallback) const;
  std::string string(const std::string& k) const;
  std::string string_or(const std::string& k, const std::string& fallback) const;
  // A string that must be well-formed UTF-8 without control characters (names, paths, labels).
  std::string text(const std::string& k) const;
  std::string text_or(const std::string& k, const std::string& fallback) const;
  // A sequence, possibly empty ("expected a sequence of <of>, got …").
  const YAML::Node& sequence(const std::string& k, const std::string& of) const;

  [[noreturn]] void fail(int line, const std::string& key, const std::string& message) const;

 private:
  const Entry* find(const std::string& k) const;
  std::string file_, path_;
  int line_ = 0;
  std::vector<Entry> entries_;
};

}  // namespace foldhand::model::io
