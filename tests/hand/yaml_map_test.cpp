// The one strict YAML reader (model/io/yaml_map.hpp) and the four file kinds that use it: an
// unknown key is refused with the nearest suggested, a key written twice is refused (in a hand
// file, an optimisation spec, a sweep spec and a benchmark objects file alike), an ill-typed value
// names file:line:key, and text must be well-formed UTF-8.
#include "model/io/yaml_map.hpp"

#include <gtest/gtest.h>

#include <string>

#include "model/hand/default_hand.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/io/input_error.hpp"
#include "optimize/spec/optimization_spec.hpp"
#include "studies/benchmark/grasp_benchmark.hpp"
#include "studies/sweep/sweep_spec.hpp"

namespace io = foldhand::io;
namespace fm = foldhand::model;
using foldhand::InputError;

namespace {

struct Caught {
  bool thrown = false;
  std::string file, key, what;
  int line = 0;
};

template <typename F>
Caught catch_input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return {true, e.file(), e.key(), e.what(), e.line()};
  }
  return {};
}

Caught map_error(const std::string& text, const std::vector<std::string>& keys) {
  return catch_input_error([&] {
    const YAML::Node n = io::load_yaml(text, "f.yaml");
    const io::YamlMap m(n, "f.yaml", "top", keys);
  });
}

TEST(YamlMap, UnknownKeySuggestsTheNearestAndListsKeysWhenFar) {
  const Caught near = map_error("alpha: 1\nbetta: 2\n", {"alpha", "beta"});
  ASSERT_TRUE(near.thrown);
  EXPECT_EQ(near.key, "top.betta");
  EXPECT_EQ(near.line, 2);
  EXPECT_NE(near.what.find("unknown key 'betta'; did you mean 'beta'?"), std::string::npos)
      << near.what;
  EXPECT_EQ(near.what.find("valid keys here"), std::string::npos) << near.what;
  const Caught far = map_error("zzzzzzzz: 1\n", {"alpha", "beta"});
  ASSERT_TRUE(far.thrown);
  EXPECT_NE(far.what.find("(valid keys here: alpha, beta)"), std::string::npos) << far.what;
}

TEST(YamlMap, RepeatedKeyIsRefusedNamingBothLines) {
  const Caught c = map_error("alpha: 1\nbeta: 2\nalpha: 3\n", {"alpha", "beta"});
  ASSERT_TRUE(c.thrown);
  EXPECT_EQ(c.key, "top.alpha");
  EXPECT_EQ(c.line, 3);
  EXPECT_NE(c.what.find("duplicate key 'alpha' (written twice; first at line 1)"),
            std::string::npos)
      << c.what;
}

TEST(YamlMap, NotAMappingAndNonScalarKeys) {
  const Caught seq = map_error("[1, 2]\n", {"a"});
  ASSERT_TRUE(seq.thrown);
  EXPECT_NE(seq.what.find("expected a mapping (key: value lines), got a sequence"),
            std::string::npos)
      << seq.what;
  const Caught key = map_error("? [1, 2]\n: 3\n", {"a"});
  ASSERT_TRUE(key.thrown);
  EXPECT_NE(key.what.find("keys must be plain names"), std::string::npos) << key.what;
}

TEST(YamlMap, TypedValuesNameFileLineAndKey) {
  const YAML::Node n = io::load_yaml(
      "a: fourteen\nb: \"4\"\nc: .inf\nd: 1.5\ne: 2.5\nf: [1]\ng: maybe\nh: 1e999\nok: 3\n",
      "f.yaml");
  const io::YamlMap m(n, "f.yaml", "", {"a", "b", "c", "d", "e", "f", "g", "h", "ok"});
  struct Case {
    std::function<void()> read;
    std::string key;
    int line;
    std::string says;
  };
  const std::vector<Case> cases = {
      {[&] { m.number("a", "mm"); }, "a", 1, "expected a number in mm, got 'fourteen'"},
      {[&] { m.number("b"); }, "b", 2, "got the quoted string \"4\""},
      {[&] { m.number("c"); }, "c", 3, "every number must be finite"},
      {[&] { m.integer("d"); }, "d", 4, "expected an integer, got '1.5'"},
      {[&] { m.count("e", 1); }, "e", 5, "expected a whole number ≥ 1, got '2.5'"},
      {[&] { m.string("f"); }, "f", 6, "expected a string, got a sequence"},
      {[&] { m.boolean_or("g", true); }, "g", 7, "expected true or false"},
      {[&] { m.number("h"); }, "h", 8, "out of the double range"},
      {[&] { m.need("missing", "a number"); }, "missing", 1, "missing required key"},
      {[&] { m.sequence("ok", "numbers"); }, "ok", 9, "expected a sequence of numbers"},
  };
  for (const auto& c : cases) {
    const Caught e = catch_input_error(c.read);
    ASSERT_TRUE(e.thrown) << c.key;
    EXPECT_EQ(e.file, "f.yaml");
    EXPECT_EQ(e.key, c.key);
    EXPECT_EQ(e.line, c.line) << e.what;
    EXPECT_NE(e.what.find(c.says), std::string::npos) << e.what;
  }
  EXPECT_EQ(m.number("ok"), 3.0);
  EXPECT_EQ(m.integer_or("absent", 7), 7);
}

TEST(YamlMap, TextMustBeWellFormedUtf8WithoutControlCharacters) {
  const YAML::Node n = io::load_yaml("a: \"ab\xff\"\nb: \"x\\ty\"\nc: \"caf\\u00e9\"\n", "f.yaml");
  const io::YamlMap m(n, "f.yaml", "", {"a", "b", "c"});
  const Caught bad = catch_input_error([&] { m.text("a"); });
  ASSERT_TRUE(bad.thrown);
  EXPECT_EQ(bad.key, "a");
  const Caught ctl = catch_input_error([&] { m.text("b"); });
  ASSERT_TRUE(ctl.thrown);
  EXPECT_NE(ctl.what.find("control characters"), std::string::npos) << ctl.what;
  EXPECT_EQ(m.text("c"), "caf\xc3\xa9");
}

TEST(YamlMap, SyntaxErrorNamesTheLine) {
  const Caught c = catch_input_error([] { io::load_yaml("a: 1\nb: [1, 2\n", "f.yaml"); });
  ASSERT_TRUE(c.thrown);
  EXPECT_GT(c.line, 0);
  EXPECT_NE(c.what.find("not valid YAML"), std::string::npos) << c.what;
}

// ---- the repeated-key rule in each file kind ----

TEST(RepeatedKey, HandFileRefusesIt) {
  std::string t = fm::hand_to_yaml(fm::default_hand());
  const std::string at = "  friction_mu: ";
  const size_t p = t.find(at);
  ASSERT_NE(p, std::string::npos);
  t.insert(p, "  friction_mu: 0.5\n");
  const Caught c = catch_input_error([&] { fm::parse_hand_yaml(t, "h.yaml"); });
  ASSERT_TRUE(c.thrown);
  EXPECT_EQ(c.key, "contact.friction_mu");
  EXPECT_NE(c.what.find("written twice"), std::string::npos) << c.what;
}

TEST(RepeatedKey, OptimisationSpecRefusesIt) {
  const std::string spec =
      "variables:\n"
      "  - {path: \"palm.layer_offset_d_mm\", min: 4, max: 7}\n"
      "objective:\n"
      "  - {metric: eta, config: [1, 2], palm: adducted}\n"
      "algorithm:\n"
      "  global: none\n"
      "  local: LN_BOBYQA\n"
      "  local: LN_COBYLA\n";
  const Caught c = catch_input_error(
      [&] { foldhand::optimize::parse_optimization_spec(spec, "o.yaml", fm::default_hand()); });
  ASSERT_TRUE(c.thrown);
  EXPECT_EQ(c.key, "algorithm.local");
  EXPECT_EQ(c.line, 8);
  EXPECT_NE(c.what.find("written twice"), std::string::npos) << c.what;
  // And in a variable's own mapping.
  const Caught v = catch_input_error([&] {
    foldhand::optimize::parse_optimization_spec(
        "variables:\n  - {path: \"palm.layer_offset_d_mm\", min: 4, max: 7, max: 8}\n"
        "objective:\n  - {metric: eta, config: [1, 2], palm: adducted}\n",
        "o.yaml", fm::default_hand());
  });
  ASSERT_TRUE(v.thrown);
  EXPECT_EQ(v.key, "variables[0].max");
}

TEST(RepeatedKey, SweepSpecRefusesIt) {
  const std::string spec =
      "design: grid\n"
      "parameters:\n"
      "  - {path: \"palm.layer_offset_d_mm\", min: 4, max: 7, steps: 2, steps: 3}\n"
      "metrics:\n"
      "  - {metric: eta, config: [1, 2, 3], palm: folding}\n";
  const Caught c = catch_input_error(
      [&] { foldhand::studies::sweep::parse_sweep_spec(spec, "s.yaml", fm::default_hand()); });
  ASSERT_TRUE(c.thrown);
  EXPECT_EQ(c.key, "parameters[0].steps");
  EXPECT_EQ(c.line, 3);
  EXPECT_NE(c.what.find("written twice"), std::string::npos) << c.what;
}

TEST(RepeatedKey, ObjectsFileRefusesIt) {
  const Caught c = catch_input_error([] {
    foldhand::studies::benchmark::parse_objects_yaml(
        "objects:\n  - {name: a, shape: box, size_mm: 5, mass_g: 1, mass_g: 2}\n", "o.yaml");
  });
  ASSERT_TRUE(c.thrown);
  EXPECT_EQ(c.key, "objects[0].mass_g");
  EXPECT_NE(c.what.find("written twice"), std::string::npos) << c.what;
  const Caught top = catch_input_error([] {
    foldhand::studies::benchmark::parse_objects_yaml(
        "objects:\n  - {name: a, shape: box, size_mm: 5, mass_g: 1}\nobjects: []\n", "o.yaml");
  });
  ASSERT_TRUE(top.thrown);
  EXPECT_EQ(top.key, "objects");
  EXPECT_EQ(top.line, 3);
  // A quoted number is a string here too.
  const Caught quoted = catch_input_error([] {
    foldhand::studies::benchmark::parse_objects_yaml(
        "objects:\n  - {name: a, shape: box, size_mm: \"5\", mass_g: 1}\n", "o.yaml");
  });
  ASSERT_TRUE(quoted.thrown);
  EXPECT_EQ(quoted.key, "objects[0].size_mm");
  EXPECT_NE(quoted.what.find("quoted string"), std::string::npos) << quoted.what;
}

}  // namespace
