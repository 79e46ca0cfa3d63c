// The typed hand-parameter editor (model/hand/hand_parameter.cpp, through the schema's field
// table) against the route it replaced, kept verbatim in hand_parameter_roundtrip.hpp (write the
// canonical file, edit its YAML tree, re-read it). On the default hand, the suite's variants (fewer
// and more fingers, three phalanges, a fixed palm, no thumb, the thumb last) and a hand with
// springs by rate and by stainless geometry: the same paths are listed, every path reads the same
// double, and every edit — in range, out of range, fractional integers, rates set on springs given
// by wire geometry (which replace the geometry), several values at once — gives a byte-identical
// canonical hand or the same error message.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "model/hand/default_hand.hpp"
#include "model/hand/hand_parameter.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/io/input_error.hpp"
#include "tests/hand/hand_parameter_roundtrip.hpp"
#include "tests/support/variant_hands.hpp"

namespace fm = foldhand::model;
namespace rt = foldhand::testing::roundtrip;
namespace ft = foldhand::testing;

namespace {

// A hand as a file gives it (the old route always returned a re-read hand).
fm::Hand canonical(const fm::Hand& h) {
  return fm::parse_hand_yaml(fm::hand_to_yaml(h), "<variant>");
}

std::vector<std::pair<std::string, fm::Hand>> hands() {
  std::vector<std::pair<std::string, fm::Hand>> out = {{"default", fm::default_hand()}};
  for (const auto& v : ft::folding_variants()) out.push_back({v.id, v.hand});
  out.push_back({"fixed_palm", ft::variant_fixed_palm()});
  out.push_back({"no_thumb", ft::variant_no_thumb()});
  out.push_back({"thumb_last", ft::variant_thumb_last_little_side()});
  // Springs by rate on the fingers, by stainless wire geometry on the palm.
  fm::Hand mixed = fm::default_hand();
  mixed.name = "mixed springs";
  for (auto& f : mixed.fingers) {
    f.base.spring.geometry.reset();
    f.base.spring.rate_nm_per_rad = 7.5e-3;
  }
  for (auto& s : mixed.palm.springs)
    if (s.spring.geometry) s.spring.geometry->material = fm::WireMaterial::kStainless302;
  for (auto& s : mixed.palm.springs)
    if (s.spring.geometry)
      s.spring.rate_nm_per_rad = fm::torsion_rate_nm_per_rad(*s.spring.geometry);
  out.push_back({"mixed_springs", mixed});
  for (auto& [id, h] : out) h = canonical(h);
  return out;
}

struct Outcome {
  bool ok = false;
  std::string text;  // the canonical hand, or the error message
};

Outcome run(const std::function<fm::Hand()>& f) {
  try {
    return {true, fm::hand_to_yaml(f())};
  } catch (const foldhand::InputError& e) {
    return {false, e.what()};
  }
}

void expect_same_set(const fm::Hand& h, const std::vector<fm::HandParameterValue>& values,
                     const std::string& what) {
  const Outcome typed = run([&] { return fm::set_hand_parameters(h, values, "spec.yaml", 4); });
  const Outcome old = run([&] { return rt::set_hand_parameters(h, values, "spec.yaml", 4); });
  EXPECT_EQ(typed.ok, old.ok) << what << "\ntyped: " << typed.text << "\nold: " << old.text;
  EXPECT_EQ(typed.text, old.text) << what;
}

// The values tried at a path holding v: a small move, beyond any bound, a fraction (refused by
// integer keys), a negative; fewer on the other hands (each edit by the old route costs ms).
std::vector<double> trial_values(double v, int how_many) {
  const std::vector<double> all = {v * 1.013 + 0.37, 1e12, v + 0.5, -v - 2};
  return {all.begin(), all.begin() + how_many};
}

TEST(HandParameterEquivalence, SameListsAndReadsAsTheFileRoute) {
  for (const auto& [id, h] : hands()) {
    const auto paths = fm::list_hand_parameters(h);
    EXPECT_EQ(paths, rt::list_hand_parameters(h)) << id;
    EXPECT_GT(paths.size(), 50u) << id;
    // Every path on the default hand, every third on the others (the old route costs ms a read).
    for (size_t i = 0; i < paths.size(); i += id == "default" ? 1 : 3)
      EXPECT_EQ(fm::get_hand_parameter(h, paths[i]), rt::get_hand_parameter(h, paths[i]))
          << id << " " << paths[i];
  }
}

TEST(HandParameterEquivalence, EveryPathEditsAsTheFileRoute) {
  for (const auto& [id, h] : hands()) {
    auto paths = fm::list_hand_parameters(h);
    // The rate of a spring given by wire geometry is readable and settable though not written.
    for (size_t i = 0; i < h.fingers.size(); ++i)
      paths.push_back("fingers[" + std::to_string(i) + "].base.spring.rate_nmm_per_rad");
    for (size_t i = 0; i < h.palm.springs.size(); ++i)
      paths.push_back("palm.springs[" + std::to_string(i) + "].spring.rate_nmm_per_rad");
    // Every path with four values on the default hand, with two on the fixed palm and the mixed
    // springs; every fourth path with one value elsewhere; rates of geometry springs always.
    const int values = id == "default" ? 4 : (id == "fixed_palm" || id == "mixed_springs") ? 2 : 1;
    for (size_t i = 0; i < paths.size(); ++i) {
      const std::string& p = paths[i];
      if (values == 1 && i % 4 != 0 && p.find("rate_nmm_per_rad") == std::string::npos) continue;
      const double v = rt::get_hand_parameter(h, p);
      EXPECT_EQ(fm::get_hand_parameter(h, p), v) << id << " " << p;
      for (double x : trial_values(v, values))
        expect_same_set(h, {{p, x}}, id + " " + p + " = " + std::to_string(x));
    }
  }
}

TEST(HandParameterEquivalence, SeveralValuesAtOnce) {
  for (const auto& [id, h] : hands()) {
    const auto paths = fm::list_hand_parameters(h);
    for (size_t i = 0; i + 7 < paths.size(); i += 21) {
      const double a = rt::get_hand_parameter(h, paths[i]);
      const double b = rt::get_hand_parameter(h, paths[i + 7]);
      expect_same_set(h, {{paths[i], a * 1.01 + 0.1}, {paths[i + 7], b * 0.99 - 0.1}},
                      id + " " + paths[i] + " & " + paths[i + 7]);
    }
    expect_same_set(h, {}, id + " nothing set");
  }
}

TEST(HandParameterEquivalence, BadPathsGiveTheSameMessages) {
  const fm::Hand h = fm::default_hand();
  const std::vector<std::string> bad = {
      "",
      "palm..servo",
      "palm.",
      "fingers[",
      "fingers[]",
      "nosuch",
      "fingers.name",
      "fingers[index][0]",
      "fingers[pinky].phalanges[0].length_mm",
      "fingers[index].phalanges[9].length_mm",
      "fingers[index].phalanges[0].lenght_mm",
      "fingers[index].phalanges",
      "fingers[index].phalanges[0]",
      "fingers[index].name",
      "fingers[index].sensor",
      "fingers[thumb].sensor",
      "fingers[thumb].mount.position_mm",
      "fingers[thumb].mount.position_mm[3]",
      "fingers[thumb].mount.position_mm[x]",
      "fingers[thumb].mount.position_mm.x",
      "fingers[thumb].base.spring.material",
      "fingers[thumb].base.spring.wire_diameter_mm.x",
      "palm",
      "palm.servo",
      "palm.tendons[0].route[1]",
      "palm.tendons[0].route[7]",
      "palm.springs[thumb].spring.unloaded_angle_deg",
      "servos[0].model",
      "schema_version[0]",
  };
  for (const auto& p : bad) {
    const Outcome typed = run([&] {
      fm::get_hand_parameter(h, p, "spec.yaml", 3);
      return h;
    });
    const Outcome old = run([&] {
      rt::get_hand_parameter(h, p, "spec.yaml", 3);
      return h;
    });
    EXPECT_FALSE(typed.ok) << p;
    EXPECT_EQ(typed.text, old.text) << p;
    expect_same_set(h, {{p, 1.0}}, "set " + p);
  }
  expect_same_set(h, {{"palm.layer_offset_d_mm", NAN}}, "NaN");
  expect_same_set(h, {{"palm.layer_offset_d_mm", INFINITY}}, "inf");
}

// The typed route edits the struct in place: no text is involved, so a hand built in code keeps
// its untouched values bit for bit (the file route rounds them to file values).
TEST(HandParameterEquivalence, UntouchedValuesKeepTheirBits) {
  fm::Hand h = fm::default_hand();
  // A length no file value reaches (the canonical file rounds it to another double).
  double& len = h.fingers[1].phalanges[1].length_m;
  for (int k = 0; k < 1000 && canonical(h).fingers[1].phalanges[1].length_m == len; ++k)
    len = std::nextafter(len, 1.0);
  ASSERT_NE(canonical(h).fingers[1].phalanges[1].length_m, len);
  const fm::Hand a = fm::set_hand_parameters(h, {{"palm.layer_offset_d_mm", 6}});
  EXPECT_EQ(a.fingers[1].phalanges[1].length_m, len);
  EXPECT_EQ(a.palm.layer_offset_d_m, 6 * 1e-3);
}

}  // namespace
