// Validation without holes (issue 14, item 5): every number of the hand file within the
// plausibility bounds that model/hand/hand-file.md documents (the table is read from the document
// and each row is checked against the reader, so the two cannot drift apart), checked in the
// file's own unit on the file's own key; every string well-formed UTF-8 without control
// characters; and the fixed palm (side-0 frame only, no palm servo) read, validated and written.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "model/hand/default_hand.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/hand/spring_rate.hpp"
#include "model/io/input_error.hpp"
#include "model/io/utf8.hpp"
#include "tests/support/variant_hands.hpp"

namespace fm = foldhand::model;
namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Row {
  std::string key;  // pattern, "[]" for any index
  double lo, hi;
  bool either_sign;
  std::string unit;
};

// The "Plausibility bounds" table of hand-file.md.
std::vector<Row> documented_bounds() {
  const std::string doc =
      read_text(fs::path(FOLDHAND_SOURCE_DIR) / "model" / "hand" / "hand-file.md");
  const size_t at = doc.find("## Plausibility bounds");
  EXPECT_NE(at, std::string::npos);
  std::vector<Row> rows;
  std::stringstream ss(doc.substr(at));
  const std::regex row(
      R"(^\| `([^`]+)` \| ((?:±)?)([-0-9.e+]+) \| (?:±)?([-0-9.e+]+) \| ([^|]*) \|)");
  for (std::string l; std::getline(ss, l);) {
    std::smatch m;
    if (!std::regex_search(l, m, row)) continue;
    std::string unit = m[5].str();
    while (!unit.empty() && unit.back() == ' ') unit.pop_back();
    while (!unit.empty() && unit.front() == ' ') unit.erase(0, 1);
    rows.push_back(
        {m[1], std::stod(m[3]), std::stod(m[4]), !m[2].str().empty(), unit == "—" ? "" : unit});
  }
  return rows;
}

// "fingers[].phalanges[].length_mm" -> the first instance, "fingers[0].phalanges[0].length_mm".
std::string first_instance(std::string key) {
  for (size_t at; (at = key.find("[]")) != std::string::npos;) key.replace(at, 2, "[0]");
  return key;
}

// Sets the value at a dotted path with [i] indices in a YAML tree (creating the leaf).
void set_at(YAML::Node root, const std::string& path, const std::string& value) {
  std::vector<std::pair<std::string, int>> parts;  // key, index (−1: none)
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');) {
    const size_t b = part.find('[');
    if (b == std::string::npos) {
      parts.push_back({part, -1});
    } else {
      parts.push_back({part.substr(0, b), std::stoi(part.substr(b + 1))});
    }
  }
  YAML::Node n = root;
  for (size_t i = 0; i < parts.size(); ++i) {
    const bool last = i + 1 == parts.size();
    if (last && parts[i].second < 0) {
      n[parts[i].first] = value;
      return;
    }
    // Node::operator= assigns through the reference; reset() re-points the handle.
    YAML::Node next;
    next.reset(n[parts[i].first]);
    if (parts[i].second >= 0) {
      if (last) {
        next[parts[i].second] = value;
        return;
      }
      YAML::Node elem;
      elem.reset(next[parts[i].second]);
      next.reset(elem);
    }
    n.reset(next);
  }
}

std::string emit(const YAML::Node& n) {
  YAML::Emitter e;
  e << n;
  return std::string(e.c_str()) + "\n";
}

struct Refusal {
  bool refused = false;
  std::string key, what;
  int line = 0;
};

Refusal parse(const std::string& text) {
  Refusal r;
  try {
    fm::parse_hand_yaml(text, "b.yaml");
  } catch (const foldhand::InputError& e) {
    r = {true, e.key(), e.what(), e.line()};
  }
  return r;
}

std::string number_text(double x) {
  std::ostringstream o;
  o.precision(17);
  o << x;
  return o.str();
}

// Numeric leaves of a YAML tree, as patterns ("[]" for indices).
void numeric_patterns(const YAML::Node& n, const std::string& path, std::set<std::string>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n)
      numeric_patterns(kv.second, path.empty() ? kv.first.Scalar() : path + "." + kv.first.Scalar(),
                       out);
  } else if (n.IsSequence()) {
    for (const auto& e : n) numeric_patterns(e, path + "[]", out);
  } else if (n.IsScalar() && n.Tag() == "?") {
    double x;
    if (YAML::convert<double>::decode(n, x)) out.insert(path);
  }
}

const std::set<std::string> kIntegerKeys = {"schema_version",      "palm.frames[].side",
                                            "palm.frames[].layer", "servos[].channel",
                                            "servos[].direction",  "sensors[].front_end.adc_bits"};

TEST(HandBounds, EveryNumericKeyOfTheFileHasADocumentedBound) {
  const auto rows = documented_bounds();
  ASSERT_GE(rows.size(), 50u);
  std::set<std::string> documented;
  for (const auto& r : rows) documented.insert(r.key);
  // The canonical default, plus a spring given by rate, covers every numeric key of the schema.
  fm::Hand h = fm::default_hand();
  h.fingers[0].base.spring.geometry.reset();
  h.palm.springs[0].spring.geometry.reset();
  std::set<std::string> keys;
  numeric_patterns(YAML::Load(fm::hand_to_yaml(h)), "", keys);
  ASSERT_GE(keys.size(), 50u);
  for (const auto& k : keys) {
    if (kIntegerKeys.count(k)) continue;
    EXPECT_TRUE(documented.count(k)) << "numeric key without a documented bound: " << k;
  }
  for (const auto& d : documented)
    EXPECT_TRUE(keys.count(d) || d.find("rate_nmm_per_rad") != std::string::npos)
        << "documented bound for a key the file does not have: " << d;
}

// Each documented row against the reader: just outside either end is refused on that key with the
// documented range in the key's unit; the two ends themselves are not refused as out of bounds.
TEST(HandBounds, DocumentedBoundsAreTheReadersBounds) {
  const std::string base = fm::hand_to_yaml(fm::default_hand());
  const YAML::Node root = YAML::Load(base);
  for (const auto& row : documented_bounds()) {
    SCOPED_TRACE(row.key);
    const std::string key = first_instance(row.key);
    const double span = row.hi - row.lo;
    std::vector<double> outside = {row.hi + 0.5 * span + 1, 1e308, -1e308};
    outside.push_back(row.either_sign ? 0.0 : row.lo - 0.5 * std::max(std::fabs(row.lo), 1e-6));
    for (double v : outside) {
      YAML::Node t = YAML::Clone(root);
      set_at(t, key, number_text(v));
      const Refusal r = parse(emit(t));
      ASSERT_TRUE(r.refused) << "accepted " << v;
      EXPECT_EQ(r.key, key) << r.what;
      // "expected [±]LO…HI UNIT": the documented numbers and unit.
      std::smatch m;
      const std::regex said("expected ((?:±)?)([-0-9.e+]+)…([-0-9.e+]+)( [^ ,(]+)?");
      ASSERT_TRUE(std::regex_search(r.what, m, said)) << r.what;
      EXPECT_EQ(!m[1].str().empty(), row.either_sign) << r.what;
      EXPECT_EQ(std::stod(m[2]), row.lo) << r.what;
      EXPECT_EQ(std::stod(m[3]), row.hi) << r.what;
      EXPECT_EQ(m[4].str(), row.unit.empty() ? "" : " " + row.unit) << r.what;
      EXPECT_GT(r.line, 0) << r.what;
    }
    for (double v : {row.lo, row.hi}) {
      YAML::Node t = YAML::Clone(root);
      set_at(t, key, number_text(v));
      const Refusal r = parse(emit(t));
      // Relations with other keys may refuse an end (pulse_min = 100000 > neutral); the bound
      // itself must not.
      if (r.refused) {
        EXPECT_EQ(r.what.find("expected "), std::string::npos) << v << ": " << r.what;
      }
    }
  }
}

TEST(HandBounds, HugeLengthIsRefusedInMillimetresOnItsKey) {
  std::string t = fm::hand_to_yaml(fm::default_hand());
  const std::string from = "length_mm: 46\n";  // fingers[1].phalanges[0]
  const size_t at = t.find(from);
  ASSERT_NE(at, std::string::npos);
  t.replace(at, from.size(), "length_mm: 1e308\n");
  const int line = 1 + static_cast<int>(std::count(t.begin(), t.begin() + at, '\n'));
  const Refusal r = parse(t);
  ASSERT_TRUE(r.refused);
  EXPECT_EQ(r.key, "fingers[1].phalanges[0].length_mm");
  EXPECT_EQ(r.line, line);
  EXPECT_NE(r.what.find("'fingers[1].phalanges[0].length_mm': expected 1…500 mm, got 1e+308"),
            std::string::npos)
      << r.what;
}

// A value whose SI conversion would overflow (N/mm × 1000) is refused in the file's unit on its
// own key, never as "inf" or on a derived neighbour.
TEST(HandBounds, OverflowingConversionIsRefusedOnTheKeyAsWritten) {
  YAML::Node t = YAML::Load(fm::hand_to_yaml(fm::default_hand()));
  set_at(t, "fingers[2].phalanges[1].dorsal_spring.rate_n_per_mm", "1e306");
  const Refusal r = parse(emit(t));
  ASSERT_TRUE(r.refused);
  EXPECT_EQ(r.key, "fingers[2].phalanges[1].dorsal_spring.rate_n_per_mm");
  EXPECT_NE(r.what.find("expected 0.00001…10000 N/mm, got 1e+306"), std::string::npos) << r.what;
  EXPECT_EQ(r.what.find("inf"), std::string::npos) << r.what;
}

TEST(HandBounds, HandBuiltInCodeIsBoundedInFileUnits) {
  fm::Hand h = fm::default_hand();
  h.fingers[1].phalanges[0].length_m = 700 * 1e-3;  // as a file gives it
  try {
    fm::validate_hand(h, "<code>");
    FAIL() << "accepted a 700 mm phalanx";
  } catch (const foldhand::InputError& e) {
    EXPECT_EQ(e.key(), "fingers[1].phalanges[0].length_mm");
    EXPECT_NE(std::string(e.what()).find("expected 1…500 mm, got 700"), std::string::npos)
        << e.what();
  }
  // A geometry spring whose resolved rate leaves the bounds names the spring, not an absent key.
  h = fm::default_hand();
  auto& g = *h.fingers[0].base.spring.geometry;
  g.wire_diameter_m = 0.05e-3;
  g.outer_diameter_m = 300e-3;
  g.total_coils = 1000;
  h.fingers[0].base.spring.rate_nm_per_rad = fm::torsion_rate_nm_per_rad(g);
  try {
    fm::validate_hand(h, "<code>");
    FAIL() << "accepted a 1e-7 N·mm/rad spring";
  } catch (const foldhand::InputError& e) {
    EXPECT_EQ(e.key(), "fingers[0].base.spring");
    EXPECT_NE(std::string(e.what()).find("wire geometry resolves"), std::string::npos) << e.what();
  }
  // The exact ends, reached from SI, are accepted.
  h = fm::default_hand();
  h.fingers[1].phalanges[0].length_m = 500 * 1e-3;
  h.fingers[1].phalanges[1].length_m = 1 * 1e-3;
  EXPECT_NO_THROW(fm::validate_hand(h, "<code>"));
}

TEST(HandBounds, ListSizesAreBounded) {
  fm::Hand h = fm::default_hand();
  for (int i = 0; i < 12; ++i) {
    fm::Finger f = h.fingers[2];
    f.name = "extra" + std::to_string(i);
    f.sensor.clear();
    h.fingers.push_back(f);
  }
  try {
    fm::validate_hand(h, "<code>");
    FAIL() << "accepted 17 fingers";
  } catch (const foldhand::InputError& e) {
    EXPECT_EQ(e.key(), "fingers[16]");
  }
}

// ---- strings ----

TEST(Utf8, WellFormednessFollowsRfc3629) {
  using foldhand::io::is_valid_utf8;
  using foldhand::io::utf8_invalid_at;
  EXPECT_TRUE(is_valid_utf8(""));
  EXPECT_TRUE(is_valid_utf8("plain ascii"));
  EXPECT_TRUE(
      is_valid_utf8("ünïcode € 𝄞 \xed\x9f\xbf \xf4\x8f\xbf\xbf"));  // up to U+D7FF, U+10FFFF
  EXPECT_EQ(utf8_invalid_at("ab\xff"), 2u);
  EXPECT_EQ(utf8_invalid_at("\x80"), 0u);              // stray continuation
  EXPECT_EQ(utf8_invalid_at("x\xc0\xaf"), 1u);         // overlong '/'
  EXPECT_EQ(utf8_invalid_at("\xe0\x80\xaf"), 0u);      // overlong 3-byte
  EXPECT_EQ(utf8_invalid_at("\xed\xa0\x80"), 0u);      // surrogate U+D800
  EXPECT_EQ(utf8_invalid_at("\xf4\x90\x80\x80"), 0u);  // above U+10FFFF
  EXPECT_EQ(utf8_invalid_at("\xf0\x9d\x84"), 0u);      // truncated
  EXPECT_EQ(utf8_invalid_at("ok \xc3\xbc \xc3"), 6u);  // truncated after a good 'ü'
  EXPECT_EQ(foldhand::io::utf8_printable("a\xff\x01ü"), "a\\xff\\x01ü");
  EXPECT_EQ(foldhand::io::utf8_escape_invalid("a\xff\nü\xc3"), "a\\xff\nü\\xc3");
}

TEST(HandStrings, EveryStringIsCheckedForUtf8OnItsKey) {
  // Bad bytes put into each string of the hand, written by hand_to_yaml (which copies them raw
  // into a quoted scalar, as a hand-edited file would carry them) and read back.
  const std::string bad = "bad\xff\xfe";
  using Edit = std::function<void(fm::Hand&)>;
  const std::vector<std::pair<std::string, Edit>> cases = {
      {"name", [&](fm::Hand& h) { h.name = bad; }},
      {"palm.servo", [&](fm::Hand& h) { h.palm.servo = bad; }},
      {"palm.frames[1].name", [&](fm::Hand& h) { h.palm.frames[1].name = bad; }},
      {"palm.springs[0].inner", [&](fm::Hand& h) { h.palm.springs[0].inner = bad; }},
      {"palm.springs[0].outer", [&](fm::Hand& h) { h.palm.springs[0].outer = bad; }},
      {"palm.tendons[0].name", [&](fm::Hand& h) { h.palm.tendons[0].name = bad; }},
      {"palm.tendons[0].route[1]", [&](fm::Hand& h) { h.palm.tendons[0].route[1] = bad; }},
      {"fingers[1].name", [&](fm::Hand& h) { h.fingers[1].name = bad; }},
      {"fingers[1].frame", [&](fm::Hand& h) { h.fingers[1].frame = bad; }},
      {"fingers[1].servo", [&](fm::Hand& h) { h.fingers[1].servo = bad; }},
      {"fingers[1].sensor", [&](fm::Hand& h) { h.fingers[1].sensor = bad; }},
      {"servos[2].name", [&](fm::Hand& h) { h.servos[2].name = bad; }},
      {"servos[2].model", [&](fm::Hand& h) { h.servos[2].model = bad; }},
      {"sensors[3].name", [&](fm::Hand& h) { h.sensors[3].name = bad; }},
      {"sensors[3].finger", [&](fm::Hand& h) { h.sensors[3].finger = bad; }},
      {"sensors[3].model", [&](fm::Hand& h) { h.sensors[3].model = bad; }},
  };
  for (const auto& [key, edit] : cases) {
    SCOPED_TRACE(key);
    fm::Hand h = fm::default_hand();
    edit(h);
    const std::string text = fm::hand_to_yaml(h);
    ASSERT_NE(text.find(bad), std::string::npos);
    const Refusal r = parse(text);
    ASSERT_TRUE(r.refused);
    EXPECT_EQ(r.key, key) << r.what;
    EXPECT_GT(r.line, 0) << r.what;
    EXPECT_NE(r.what.find("is not valid UTF-8 (byte 0xff"), std::string::npos) << r.what;
    EXPECT_TRUE(foldhand::io::is_valid_utf8(r.what)) << "the message itself must be UTF-8";
    // The same hand built in code is refused on the same key (line 0).
    try {
      fm::validate_hand(h, "<code>");
      ADD_FAILURE() << "validate_hand accepted it";
    } catch (const foldhand::InputError& e) {
      EXPECT_EQ(e.key(), key);
    }
  }
}

TEST(HandStrings, ControlCharactersAndOverlongNamesAreRefused) {
  std::string t = fm::hand_to_yaml(fm::default_hand());
  const std::string from = "\nname: ";
  const size_t at = t.find(from);
  ASSERT_NE(at, std::string::npos);
  const size_t eol = t.find('\n', at + 1);
  std::string bell = t;
  bell.replace(at, eol - at, "\nname: \"ring\\x07bell\"");
  Refusal r = parse(bell);
  ASSERT_TRUE(r.refused);
  EXPECT_EQ(r.key, "name");
  EXPECT_NE(r.what.find("control characters"), std::string::npos) << r.what;
  std::string longname = t;
  longname.replace(at, eol - at, "\nname: " + std::string(300, 'x'));
  r = parse(longname);
  ASSERT_TRUE(r.refused);
  EXPECT_EQ(r.key, "name");
  // An unknown key with bad bytes is reported with the bytes escaped.
  std::string badkey = t;
  badkey.replace(at, 1, "\nn\xffme: x\n");
  r = parse(badkey);
  ASSERT_TRUE(r.refused);
  EXPECT_TRUE(foldhand::io::is_valid_utf8(r.what)) << r.what;
  // A hand built in code is held to the same rule.
  fm::Hand h = fm::default_hand();
  h.servos[1].model = "HPS\xc3";
  try {
    fm::validate_hand(h, "<code>");
    FAIL();
  } catch (const foldhand::InputError& e) {
    EXPECT_EQ(e.key(), "servos[1].model");
  }
}

TEST(HandStrings, ValidUnicodeReachesJson) {
  fm::Hand h = fm::default_hand();
  h.name = "Hand ü € 𝄞";
  ASSERT_NO_THROW(fm::validate_hand(h, "<code>"));
  const auto j = nlohmann::json::parse(fm::hand_to_json(h));
  EXPECT_EQ(j.at("name").get<std::string>(), h.name);
}

// ---- fixed palm ----

fm::Hand fixed_palm_from_default() {
  fm::Hand h = fm::default_hand();
  h.palm = fm::Palm{};
  fm::PalmFrame mid;
  mid.name = "middle";
  h.palm.frames = {mid};
  for (auto& f : h.fingers) f.frame = "middle";
  h.servos.pop_back();  // palm_servo
  return h;
}

void expect_byte_stable(const fm::Hand& h) {
  const std::string y1 = fm::hand_to_yaml(h);
  const fm::Hand h1 = fm::parse_hand_yaml(y1, "<rt>");
  EXPECT_EQ(fm::hand_to_yaml(h1), y1);
  EXPECT_EQ(fm::canonical_hand_sha256(h1), fm::canonical_hand_sha256(h));
  EXPECT_EQ(h1.palm.servo, h.palm.servo);
  EXPECT_EQ(h1.palm.pulley_radius_m, h.palm.pulley_radius_m);
  EXPECT_EQ(h1.palm.hole_radius_l1_m, h.palm.hole_radius_l1_m);
}

TEST(FixedPalm, ExampleValidatesAndRoundTripsByteForByte) {
  const fs::path p =
      fs::path(FOLDHAND_SOURCE_DIR) / "examples" / "hands" / "fixed_palm_three_fingers.yaml";
  fm::Hand h;
  ASSERT_NO_THROW(h = fm::load_hand_file(p.string()));
  EXPECT_EQ(h.palm.frames.size(), 1u);
  EXPECT_EQ(h.palm.frames[0].side, 0);
  EXPECT_TRUE(h.palm.servo.empty());
  EXPECT_TRUE(h.palm.springs.empty());
  EXPECT_TRUE(h.palm.tendons.empty());
  EXPECT_EQ(h.palm.pulley_radius_m, 0.0);
  ASSERT_EQ(h.fingers.size(), 3u);
  for (const auto& f : h.fingers) EXPECT_EQ(f.frame, "middle") << f.name;
  expect_byte_stable(h);
  const std::string y = fm::hand_to_yaml(h);
  EXPECT_EQ(y.find("servo: palm"), std::string::npos);
  EXPECT_EQ(y.find("\n  pulley_radius_mm:"), std::string::npos) << y;  // no palm pulley written
  const auto j = nlohmann::json::parse(fm::hand_to_json(h));
  EXPECT_FALSE(j.at("palm").contains("servo"));
  EXPECT_FALSE(j.at("palm").contains("pulley_radius_mm"));
  EXPECT_EQ(j.at("palm").at("frames").size(), 1u);
}

TEST(FixedPalm, BuiltInCodeAndWithGivenNumbers) {
  fm::Hand h = fixed_palm_from_default();
  ASSERT_NO_THROW(fm::validate_hand(h, "<fixed>"));
  expect_byte_stable(h);
  // Numbers a designer chose to give are kept, checked and written back.
  h.palm.hole_radius_l1_m = 20e-3;
  h.palm.layer_offset_d_m = 5e-3;
  ASSERT_NO_THROW(fm::validate_hand(h, "<fixed>"));
  expect_byte_stable(h);
  EXPECT_NE(fm::hand_to_yaml(h).find("hole_radius_l1_mm: 20\n"), std::string::npos);
  h.palm.layer_offset_d_m = 1e308;
  EXPECT_THROW(fm::validate_hand(h, "<fixed>"), foldhand::InputError);
  // A fixed palm that names a servo keeps the mechanism numbers required.
  h = fixed_palm_from_default();
  h.servos.push_back(fm::default_hand().servos.back());
  h.palm.servo = "palm_servo";
  try {
    fm::validate_hand(h, "<fixed>");
    FAIL() << "accepted a palm servo without pulley";
  } catch (const foldhand::InputError& e) {
    EXPECT_EQ(e.key(), "palm.hole_radius_l1_mm");
  }
}

TEST(FixedPalm, MovingFramesStillNeedTheirServoAndMechanism) {
  // The default palm without its servo line: refused on palm.servo.
  std::string t = fm::hand_to_yaml(fm::default_hand());
  const std::string servo_line = "  servo: palm_servo\n";
  const size_t at = t.find(servo_line);
  ASSERT_NE(at, std::string::npos);
  std::string no_servo = t;
  no_servo.erase(at, servo_line.size());
  Refusal r = parse(no_servo);
  ASSERT_TRUE(r.refused);
  EXPECT_EQ(r.key, "palm.servo");
  EXPECT_NE(r.what.find("moving frames"), std::string::npos) << r.what;
  // Without its pulley: the missing key is named.
  const std::string pulley_line = "  pulley_radius_mm: 8\n";
  const size_t pat = t.find(pulley_line);
  ASSERT_NE(pat, std::string::npos);
  std::string no_pulley = t;
  no_pulley.erase(pat, pulley_line.size());
  r = parse(no_pulley);
  ASSERT_TRUE(r.refused);
  EXPECT_EQ(r.key, "palm.pulley_radius_mm");
  EXPECT_NE(r.what.find("missing required key"), std::string::npos) << r.what;
}

// The variants the suite builds (tests/support/variant_hands.hpp) are all within the bounds and
// round-trip byte for byte, the fixed palm (which keeps the default's l1, d, b and pulley
// without a servo) included.
TEST(FixedPalm, SuiteVariantsValidateAndRoundTrip) {
  auto variants = foldhand::testing::folding_variants();
  variants.push_back({"fixed_palm", foldhand::testing::variant_fixed_palm()});
  for (const auto& v : variants) {
    SCOPED_TRACE(v.id);
    ASSERT_NO_THROW(fm::validate_hand(v.hand, v.id));
    expect_byte_stable(v.hand);
  }
}

}  // namespace

// A finger of more phalanges than a kinematic chain holds is refused on its key at validation,
// not later by the command that builds the chain.
TEST(HandBounds, PhalangesBeyondWhatAChainHoldsAreRefusedOnTheKey) {
  fm::Hand h = fm::default_hand();
  while (h.fingers[1].phalanges.size() < 4)
    h.fingers[1].phalanges.push_back(h.fingers[1].phalanges.back());
  EXPECT_NO_THROW(fm::parse_hand_yaml(fm::hand_to_yaml(h), "four.yaml"));
  h.fingers[1].phalanges.push_back(h.fingers[1].phalanges.back());
  try {
    fm::validate_hand(h, "five.yaml");
    FAIL() << "five phalanges accepted";
  } catch (const foldhand::InputError& e) {
    EXPECT_EQ(e.key(), "fingers[1].phalanges[4]");
    EXPECT_NE(std::string(e.what()).find("at most 4"), std::string::npos) << e.what();
  }
}
