// The strict YAML mapping reader (see yaml_map.hpp).
#include "model/io/yaml_map.hpp"

#include "model/util/nearest_word.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string_view>

#include "model/io/input_error.hpp"
#include "model/io/utf8.hpp"

namespace foldhand::model::io {
namespace {

std::string child_key(const std::string& path, const std::string& k) {
  return path.empty() ? k : path + "." + k;
}

bool is_nonfinite_word(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) s.erase(0, 1);
  if (!s.empty() && s[0] == '.') s.erase(0, 1);
  return s == "inf" || s == "infinity" || s == "nan";
}

}  // namespace

int yaml_line(const YAML::Node& n) {
  return n.Mark().line + 1;  // null mark: line −1 → 0
}

std::string yaml_kind(const YAML::Node& n) {
  if (n.IsMap()) return "a mapping";
  if (n.IsSequence()) return "a sequence";
  if (n.IsNull() || !n.IsDefined()) return "nothing (null)";
  return "'" + utf8_printable(n.Scalar()) + "'";
}

std::string unknown_key_message(const std::string& key, const std::vector<std::string>& keys) {
  const std::string near = model::util::nearest(key, keys);
  std::string msg = "unknown key '" + utf8_printable(key) + "'; did you mean '" + near + "'?";
  if (model::util::edit_distance(key, near) > 3)
    msg += " (valid keys here: " + model::util::join_list(keys) + ")";
  return msg;
}

YAML::Node load_yaml(const std::string& text, const std::string& file, const std::string& prefix) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file, e.mark.line + 1, "", prefix + e.msg);
  }
}

double yaml_number(const YAML::Node& n, const std::string& file, int line, const std::string& key,
                   const std::string& unit) {
  const std::string what = "a number" + (unit.empty() ? std::string() : " in " + unit);
  if (n.IsNull() || !n.IsDefined())
    throw InputError(file, line, key, "missing value (expected " + what + ")");
  if (!n.IsScalar())
    throw InputError(file, line, key, "expected " + what + ", got " + yaml_kind(n));
  const std::string& s = n.Scalar();
  if (n.Tag() == "!")
    throw InputError(file, line, key,
                     "expected " + what + ", got the quoted string \"" + utf8_printable(s) + "\"");
  if (is_nonfinite_word(s))
    throw InputError(file, line, key,
                     "every number must be finite, got '" + utf8_printable(s) + "'");
  std::string_view sv(s);
  if (!sv.empty() && sv[0] == '+') sv.remove_prefix(1);
  double x = 0;
  const auto r = std::from_chars(sv.data(), sv.data() + sv.size(), x, std::chars_format::general);
  if (r.ec == std::errc::result_out_of_range)
    throw InputError(
        file, line, key,
        "every number must be finite, '" + utf8_printable(s) + "' is out of the double range");
  if (r.ec != std::errc() || r.ptr != sv.data() + sv.size() || sv.empty())
    throw InputError(file, line, key, "expected " + what + ", got '" + utf8_printable(s) + "'");
  if (!std::isfinite(x))
    throw InputError(file, line, key,
                     "every number must be finite, got '" + utf8_printable(s) + "'");
  return x;
}

int yaml_integer(const YAML::Node& n, const std::string& file, int line, const std::string& key) {
  if (n.IsNull() || !n.IsDefined())
    throw InputError(file, line, key, "missing value (expected an integer)");
  if (!n.IsScalar() || n.Tag() == "!")
    throw InputError(file, line, key, "expected an integer, got " + yaml_kind(n));
  std::string_view sv(n.Scalar());
  if (!sv.empty() && sv[0] == '+') sv.remove_prefix(1);
  long long x = 0;
  const auto r = std::from_chars(sv.data(), sv.data() + sv.size(), x);
  if (r.ec != std::errc() || r.ptr != sv.data() + sv.size() || sv.empty() || x < -1000000000LL ||
      x > 1000000000LL)
    throw InputError(file, line, key,
                     "expected an integer, got '" + utf8_printable(n.Scalar()) + "'");
  return static_cast<int>(x);
}

std::uint64_t yaml_count(const YAML::Node& n, const std::string& file, int line,
                         const std::string& key, std::uint64_t min_value) {
  const std::string t = n.IsScalar() ? n.Scalar() : std::string();
  std::uint64_t v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (!n.IsScalar() || n.Tag() == "!" || r.ec != std::errc() || r.ptr != t.data() + t.size() ||
      v < min_value)
    throw InputError(file, line, key,
                     "expected a whole number ≥ " + std::to_string(min_value) + ", got " +
                         (n.IsScalar() ? "'" + utf8_printable(t) + "'" : yaml_kind(n)));
  return v;
}

std::string yaml_string(const YAML::Node& n, const std::string& file, int line,
                        const std::string& key) {
  if (n.IsNull() || !n.IsDefined())
    throw InputError(file, line, key, "missing value (expected a string)");
  if (!n.IsScalar()) throw InputError(file, line, key, "expected a string, got " + yaml_kind(n));
  return n.Scalar();
}

YamlMap::YamlMap(const YAML::Node& node, std::string file, std::string path,
                 std::vector<std::string> keys, int line_hint, const std::string& expected)
    : file_(std::move(file)), path_(std::move(path)) {
  line_ = yaml_line(node) > 0 ? yaml_line(node) : line_hint;
  if (!node.IsMap()) fail(line_, path_, "expected " + expected + ", got " + yaml_kind(node));
  for (const auto& kv : node) {
    const YAML::Node k = kv.first;
    const int kline = yaml_line(k);
    if (!k.IsScalar()) fail(kline, path_, "keys must be plain names, got " + yaml_kind(k));
    const std::string name = k.Scalar();
    const std::string p = child_key(path_, utf8_printable(name));
    if (std::find(keys.begin(), keys.end(), name) == keys.end())
      fail(kline, p, unknown_key_message(name, keys));
    if (const Entry* first = find(name))
      fail(kline, p,
           "duplicate key '" + utf8_printable(name) + "' (written twice; first at line " +
               std::to_string(first->line) + ")");
    const YAML::Node v = kv.second;
    const int vline = (v.IsNull() || yaml_line(v) <= 0) ? kline : yaml_line(v);
    entries_.push_back({name, v, vline});
  }
}

const YamlMap::Entry* YamlMap::find(const std::string& k) const {
  for (const auto& e : entries_)
    if (e.key == k) return &e;
  return nullptr;
}

std::string YamlMap::key(const std::string& k) const {
  return child_key(path_, k);
}

YAML::Node YamlMap::get(const std::string& k) const {
  const Entry* e = find(k);
  return e ? e->node : YAML::Node(YAML::NodeType::Undefined);
}

int YamlMap::line_of(const std::string& k) const {
  const Entry* e = find(k);
  return e ? e->line : line_;
}

void YamlMap::fail(int line, const std::string& key, const std::string& message) const {
  throw InputError(file_, line, key, message);
}

const YAML::Node& YamlMap::need(const std::string& k, const std::string& expected) const {
  const Entry* e = find(k);
  if (!e) fail(line_, key(k), "missing required key (expected " + expected + ")");
  if (e->node.IsNull()) fail(e->line, key(k), "missing value (expected " + expected + ")");
  return e->node;
}

double YamlMap::number(const std::string& k, const std::string& unit) const {
  const std::string what = "a number" + (unit.empty() ? std::string() : " in " + unit);
  return yaml_number(need(k, what), file_, line_of(k), key(k), unit);
}

double YamlMap::number_or(const std::string& k, double fallback, const std::string& unit) const {
  return has(k) ? number(k, unit) : fallback;
}

int YamlMap::integer(const std::string& k) const {
  return yaml_integer(need(k, "an integer"), file_, line_of(k), key(k));
}

int YamlMap::integer_or(const std::string& k, int fallback) const {
  return has(k) ? integer(k) : fallback;
}

std::uint64_t YamlMap::count(const std::string& k, std::uint64_t min_value) const {
  return yaml_count(need(k, "a whole number ≥ " + std::to_string(min_value)), file_, line_of(k),
                    key(k), min_value);
}

std::uint64_t YamlMap::count_or(const std::string& k, std::uint64_t fallback,
                                std::uint64_t min_value) const {
  return has(k) ? count(k, min_value) : fallback;
}

bool YamlMap::boolean_or(const std::string& k, bool fallback) const {
  if (!has(k)) return fallback;
  const YAML::Node& n = need(k, "true or false");
  bool v = false;
  if (!n.IsScalar() || n.Tag() == "!" || !YAML::convert<bool>::decode(n, v))
    fail(line_of(k), key(k), "expected true or false, got " + yaml_kind(n));
  return v;
}

std::string YamlMap::string(const std::string& k) const {
  return yaml_string(need(k, "a string"), file_, line_of(k), key(k));
}

std::string YamlMap::string_or(const std::string& k, const std::string& fallback) const {
  return has(k) ? string(k) : fallback;
}

std::string YamlMap::text(const std::string& k) const {
  std::string s = string(k);
  require_utf8_text(s, file_, line_of(k), key(k));
  return s;
}

std::string YamlMap::text_or(const std::string& k, const std::string& fallback) const {
  return has(k) ? text(k) : fallback;
}

const YAML::Node& YamlMap::sequence(const std::string& k, const std::string& of) const {
  const YAML::Node& n = need(k, "a sequence of " + of);
  if (!n.IsSequence())
    fail(line_of(k), key(k), "expected a sequence of " + of + ", got " + yaml_kind(n));
  return n;
}

}  // namespace foldhand::model::io
