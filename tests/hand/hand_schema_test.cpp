// The hand file's schema (model/hand/hand_schema.hpp) is the one description of the file: the
// bounds table of hand-file.md is generated from it (this test prints the table to paste when the
// document drifts), the reader's keys are its keys, and every key the canonical writer emits for
// any hand — default, variants, springs by rate or geometry, a fixed palm — is a schema key.
#include "model/hand/hand_schema.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "model/hand/default_hand.hpp"
#include "model/hand/hand_yaml.hpp"
#include "tests/support/variant_hands.hpp"

namespace fm = foldhand::model;
namespace fs = foldhand::model::schema;

namespace {

std::string hand_file_md() {
  std::ifstream in(std::filesystem::path(FOLDHAND_SOURCE_DIR) / "model" / "hand" / "hand-file.md",
                   std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(HandSchema, HandFileMdBoundsTableIsTheGeneratedOne) {
  const std::string doc = hand_file_md();
  const std::string table = fs::bounds_markdown();
  const size_t at = doc.find("| key | min | max | unit | why these ends |");
  ASSERT_NE(at, std::string::npos);
  const size_t end = doc.find("\n\n", at);
  ASSERT_NE(end, std::string::npos);
  EXPECT_EQ(doc.substr(at, end + 1 - at), table)
      << "model/hand/hand-file.md's bounds table differs from the schema; paste this:\n"
      << table;
}

// The dotted key patterns of every scalar a canonical file holds.
void file_keys(const YAML::Node& n, const std::string& prefix, std::set<std::string>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n)
      file_keys(kv.second, prefix + (prefix.empty() ? "" : ".") + kv.first.Scalar(), out);
  } else if (n.IsSequence()) {
    for (const auto& e : n) file_keys(e, prefix + "[]", out);
  } else {
    out.insert(prefix);
  }
}

TEST(HandSchema, EveryKeyTheWriterEmitsIsASchemaField) {
  std::vector<fm::Hand> hands = {fm::default_hand(), foldhand::testing::variant_fixed_palm(),
                                 foldhand::testing::variant_three_phalanges()};
  fm::Hand by_rate = fm::default_hand();
  for (auto& f : by_rate.fingers) f.base.spring.geometry.reset();
  hands.push_back(by_rate);
  for (const auto& h : hands) {
    std::set<std::string> keys;
    file_keys(YAML::Load(fm::hand_to_yaml(h)), "", keys);
    for (const auto& k : keys) {
      std::string leaf = k;
      // A list of numbers or names is one field: position_mm[], route[].
      if (leaf.size() > 2 && leaf.compare(leaf.size() - 2, 2, "[]") == 0)
        leaf.resize(leaf.size() - 2);
      EXPECT_TRUE(fs::field_of(k) || fs::field_of(leaf)) << k;
    }
  }
}

TEST(HandSchema, BoundsAreFoundByAnyIndexForm) {
  const fs::Bound* b = fs::bound_of("fingers[thumb].phalanges[2].length_mm");
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->lo, 1);
  EXPECT_EQ(b->hi, 500);
  ASSERT_NE(fs::bound_of("fingers[0].mount.position_mm[2]"), nullptr);
  EXPECT_EQ(fs::bound_of("fingers[0].name"), nullptr);
  EXPECT_TRUE(fs::bound_of("sensors[0].front_end.v_ref_v")->either_sign);
  EXPECT_FALSE(fs::bound_of("sensors[0].front_end.v_ref_v")->admits(0));
  EXPECT_TRUE(fs::bound_of("sensors[0].front_end.v_ref_v")->admits(-1));
}

TEST(HandSchema, RecordsListTheFileKeysInCanonicalOrder) {
  EXPECT_EQ(fs::hand_record().keys(),
            (std::vector<std::string>{"schema_version", "name", "palm", "fingers", "servos",
                                      "sensors", "contact", "control", "envelope"}));
  EXPECT_EQ(fs::torsion_spring_record().keys(),
            (std::vector<std::string>{"rate_nmm_per_rad", "wire_diameter_mm", "outer_diameter_mm",
                                      "total_coils", "free_leg_angle_deg", "material",
                                      "unloaded_angle_deg"}));
}

}  // namespace
