// The sweep spec reader (strict errors naming line and key) and the design (pure in (spec, i)).
#include <gtest/gtest.h>

#include <string>

#include "model/hand/default_hand.hpp"
#include "model/hand/hand_parameter.hpp"
#include "model/io/input_error.hpp"
#include "studies/sweep/sweep_run.hpp"
#include "studies/sweep/sweep_spec.hpp"

namespace {

using namespace foldhand;
using namespace foldhand::studies::sweep;

const std::string kGrid = R"(design: grid
parameters:
  - {path: "fingers[index].phalanges[0].length_mm", min: 35, max: 50, steps: 4}
  - {path: "palm.layer_offset_d_mm", min: 4, max: 7, steps: 3}
metrics:
  - {metric: eta, config: [1, 2, 3], palm: folding}
  - {metric: mssv, config: [1, 2, 3, 4, 5]}
samples: 256
seed: 3
)";

// The InputError a spec raises (fails the test if it parses).
InputError error_of(const std::string& text) {
  try {
    parse_sweep_spec(text, "spec.yaml", model::default_hand());
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "spec accepted:\n" << text;
  return InputError("accepted");
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(SweepSpec, ReadsGridSpec) {
  const SweepSpec s = parse_sweep_spec(kGrid, "spec.yaml", model::default_hand());
  EXPECT_EQ(s.design, Design::kGrid);
  EXPECT_EQ(s.points, 12u);
  ASSERT_EQ(s.parameters.size(), 2u);
  EXPECT_EQ(s.parameters[1].path, "palm.layer_offset_d_mm");
  EXPECT_EQ(s.parameters[0].steps, 4);
  ASSERT_EQ(s.metrics.size(), 2u);
  EXPECT_EQ(optimize::metric_label(s.metrics[1]), "mssv(1,2,3,4,5;F)");  // palm defaults to folding
  EXPECT_EQ(s.samples, 256u);
  EXPECT_EQ(s.seed, 3u);
  EXPECT_TRUE(s.hand_file.empty());
}

TEST(SweepSpec, ErrorsNameLineAndKey) {
  struct Case {
    std::string text;
    int line;
    std::string key;
    std::string says;
  };
  const std::vector<Case> cases = {
      {replace(kGrid, "seed: 3", "seeed: 3"), 9, "seeed", "unknown key"},
      {replace(kGrid, "steps: 3}", "steps: 3, step: 1}"), 4, "parameters[1].step", "unknown key"},
      {replace(kGrid, "palm.layer_offset_d_mm", "palm.layer_offset_mm"), 4, "palm.layer_offset_mm",
       "layer_offset_d_mm"},
      {replace(kGrid, "min: 35, max: 50", "min: 50, max: 35"), 3, "parameters[0].max",
       "greater than min"},
      {replace(kGrid, "min: 4, max: 7", "min: 4, max: 4"), 4, "parameters[1].max",
       "greater than min"},
      {replace(kGrid, "steps: 4", "steps: 0"), 3, "parameters[0].steps", "≥ 1"},
      {replace(kGrid, "steps: 4", "steps: 2.5"), 3, "parameters[0].steps", "whole number"},
      {replace(kGrid, "min: 35, max: 50, steps: 4", "min: 35, max: 50"), 3, "parameters[0].steps",
       "missing"},
      {replace(kGrid, "min: 35", "min: short"), 3, "parameters[0].min", "number"},
      {replace(kGrid, "design: grid", "design: random"), 1, "design", "grid or sobol"},
      {replace(kGrid, "design: grid", "design: grid\npoints: 8"), 2, "points",
       "only for design: sobol"},
      {replace(kGrid, "design: grid", "design: sobol\npoints: 8"), 4, "parameters[0].steps",
       "unknown key"},
      {"design: grid\nparameters: []\nmetrics:\n  - {metric: eta, config: [1, 2]}\n", 2,
       "parameters", "non-empty"},
      {replace(kGrid,
               "metrics:\n  - {metric: eta, config: [1, 2, 3], palm: folding}\n  - {metric: mssv, "
               "config: [1, 2, 3, 4, 5]}\n",
               "metrics: []\n"),
       5, "metrics", "non-empty"},
      {replace(kGrid, "metric: mssv", "metric: msv"), 7, "metrics[1].metric", "not a metric"},
      {replace(kGrid, "config: [1, 2, 3, 4, 5]", "config: [2, 3]"), 7, "metrics[1].config",
       "thumb"},
      {replace(kGrid, "seed: 3", "seed: 3\nseed: 4"), 10, "seed", "written twice"},
      {replace(kGrid, "palm.layer_offset_d_mm", "fingers[index].phalanges[0].length_mm"), 4,
       "parameters[1].path", "swept twice"},
      {replace(kGrid, "samples: 256", "samples: 2"), 8, "samples", "replicates"},
      {replace(kGrid, "\"palm.layer_offset_d_mm\"", "\"palm.layer\xff\""), 4, "parameters[1].path",
       "UTF-8"},
  };
  for (const auto& c : cases) {
    const InputError e = error_of(c.text);
    EXPECT_EQ(e.file(), "spec.yaml");
    EXPECT_EQ(e.line(), c.line) << e.what();
    EXPECT_EQ(e.key(), c.key) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
  }
}

// In-hand metrics (Sec. III.C): a sphere instead of (Ω, palm); labels carry the sphere.
TEST(SweepSpec, ReadsInHandMetricsAndRefusesTheirBadKeys) {
  const std::string ok =
      replace(kGrid, "  - {metric: mssv, config: [1, 2, 3, 4, 5]}\n",
              "  - {metric: inhand_travel, diameter_mm: 65, mass_g: 11}\n"
              "  - {metric: inhand_rotation_deg, diameter_mm: 75.5, mass_g: 24}\n");
  const SweepSpec s = parse_sweep_spec(ok, "spec.yaml", model::default_hand());
  ASSERT_EQ(s.metrics.size(), 3u);
  EXPECT_EQ(optimize::metric_label(s.metrics[1]), "inhand_travel(65mm,11g)");
  EXPECT_EQ(optimize::metric_label(s.metrics[2]), "inhand_rotation_deg(75.5mm,24g)");
  EXPECT_DOUBLE_EQ(s.metrics[2].object.diameter_m, 0.0755);
  EXPECT_DOUBLE_EQ(s.metrics[2].object.mass_kg, 0.024);
  // The sphere enters the spec's identity (shards of different spheres do not merge).
  const SweepSpec other =
      parse_sweep_spec(replace(ok, "mass_g: 11", "mass_g: 12"), "spec.yaml", model::default_hand());
  EXPECT_NE(spec_sha256(s), spec_sha256(other));
  struct Case {
    std::string from, to, key, says;
  };
  const std::vector<Case> cases = {
      {"diameter_mm: 65, ", "", "metrics[1].diameter_mm", "missing"},
      {"mass_g: 11", "mass_g: -1", "metrics[1].mass_g", "> 0"},
      {"mass_g: 11", "mass_g: heavy", "metrics[1].mass_g", "> 0"},
      {"mass_g: 11}", "mass_g: 11, config: [1, 2, 3]}", "metrics[1].config",
       "unknown key for an in-hand metric"},
  };
  for (const auto& c : cases) {
    const InputError e = error_of(replace(ok, c.from, c.to));
    EXPECT_EQ(e.line(), 7) << e.what();
    EXPECT_EQ(e.key(), c.key) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
  }
}

// A shift moves several numbers by one offset: each path keeps its own value plus the offset.
const std::string kShift = R"(design: grid
parameters:
  - name: bases_y_shift_mm
    shift: ["fingers[index].mount.position_mm[1]", "fingers[middle].mount.position_mm[1]"]
    min: -20
    max: 0
    steps: 3
metrics:
  - {metric: instances, config: [1, 2, 3], palm: adducted}
samples: 64
)";

TEST(SweepSpec, ShiftMovesEveryPathByTheSameOffset) {
  const model::Hand hand = model::default_hand();
  const SweepSpec s = parse_sweep_spec(kShift, "spec.yaml", hand);
  ASSERT_EQ(s.parameters.size(), 1u);
  EXPECT_EQ(s.parameters[0].path, "bases_y_shift_mm");  // the column
  ASSERT_EQ(s.parameters[0].shift.size(), 2u);
  EXPECT_EQ(design_point(s, 0), std::vector<double>{-20});
  // Applied to the hand: each base y is its own default (86 and 88 mm) moved by −20 mm.
  const double y_index = model::get_hand_parameter(hand, s.parameters[0].shift[0]);
  const double y_middle = model::get_hand_parameter(hand, s.parameters[0].shift[1]);
  const auto values = point_hand_values(s, hand, design_point(s, 0));
  ASSERT_EQ(values.size(), 2u);
  EXPECT_DOUBLE_EQ(values[0].value, y_index - 20);
  EXPECT_DOUBLE_EQ(values[1].value, y_middle - 20);
  const model::Hand moved = model::set_hand_parameters(hand, values);
  EXPECT_NEAR(moved.fingers[1].mount.position_m.y(), hand.fingers[1].mount.position_m.y() - 0.020,
              1e-12);
  EXPECT_NEAR(moved.fingers[2].mount.position_m.y(), hand.fingers[2].mount.position_m.y() - 0.020,
              1e-12);
  EXPECT_EQ(moved.fingers[0].mount.position_m, hand.fingers[0].mount.position_m);
  // The shifted paths are part of the spec's identity; a plain spec's hash has no shift key.
  const SweepSpec one = parse_sweep_spec(
      replace(kShift, ", \"fingers[middle].mount.position_mm[1]\"", ""), "spec.yaml", hand);
  EXPECT_NE(spec_sha256(s), spec_sha256(one));
  EXPECT_EQ(spec_canonical_json(parse_sweep_spec(kGrid, "spec.yaml", hand))["parameters"][0].count(
                "shift"),
            0u);
  // A point evaluates the shifted hand (no failure reason), with its column named by `name`.
  SweepInput in;
  in.hand = hand;
  in.spec = s;
  const PointRecord p = evaluate_point(in, 0, 1);
  EXPECT_TRUE(p.ok) << p.reason;
  EXPECT_EQ(p.values, std::vector<double>{-20});  // the shift, not a base's absolute y
}

TEST(SweepSpec, ShiftErrorsNameLineAndKey) {
  struct Case {
    std::string from, to;
    int line;
    std::string key, says;
  };
  const std::vector<Case> cases = {
      {"  - name: bases_y_shift_mm\n    shift", "  - shift", 3, "parameters[0].name",
       "needs a name"},
      {"name: bases_y_shift_mm", "name: bases_y_shift", 3, "parameters[0].name", "end in _mm"},
      {"\"fingers[middle].mount.position_mm[1]\"", "\"fingers[middle].mount.rpy_deg[1]\"", 4,
       "parameters[0].shift[1]", "one unit"},
      {"\"fingers[middle].mount.position_mm[1]\"", "\"fingers[index].mount.position_mm[1]\"", 4,
       "parameters[0].shift[1]", "swept twice"},
      {"\"fingers[middle].mount.position_mm[1]\"", "\"fingers[middle].mount.position_mm[3]\"", 4,
       "fingers[middle].mount.position_mm[3]", ""},
      {"shift: [\"fingers[index].mount.position_mm[1]\", \"fingers[middle].mount.position_mm[1]\"]",
       "shift: []", 4, "parameters[0].shift", "non-empty"},
      {"    steps: 3\n", "    steps: 3\n    path: palm.layer_offset_d_mm\n", 8,
       "parameters[0].path", "unknown key"},
  };
  for (const auto& c : cases) {
    const InputError e = [&] {
      try {
        parse_sweep_spec(replace(kShift, c.from, c.to), "spec.yaml", model::default_hand());
      } catch (const InputError& err) {
        return err;
      }
      ADD_FAILURE() << "accepted: " << c.to;
      return InputError("accepted");
    }();
    EXPECT_EQ(e.line(), c.line) << e.what();
    EXPECT_EQ(e.key(), c.key) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
  }
  // A shifted path swept on its own as well.
  const std::string twice = replace(
      kShift, "metrics:",
      "  - {path: \"fingers[middle].mount.position_mm[1]\", min: 60, max: 90, steps: 2}\nmetrics:");
  const InputError e = error_of(twice);
  EXPECT_EQ(e.key(), "parameters[1].path") << e.what();
  EXPECT_NE(std::string(e.what()).find("swept twice"), std::string::npos) << e.what();
}

TEST(SweepSpec, UnquotedPathInFlowMappingGetsAHint) {
  // YAML reads [ ] inside { } as a list: the one mistake everybody makes with key paths.
  const std::string quoted = "\"fingers[index].phalanges[0].length_mm\"";
  std::string text = kGrid;
  text.replace(text.find(quoted), quoted.size(), quoted.substr(1, quoted.size() - 2));
  const InputError e = error_of(text);
  EXPECT_EQ(e.line(), 3) << e.what();
  EXPECT_NE(std::string(e.what()).find("quote a path"), std::string::npos) << e.what();
}

TEST(SweepDesign, GridIsRowMajorWithExactBounds) {
  const SweepSpec s = parse_sweep_spec(kGrid, "spec.yaml", model::default_hand());
  ASSERT_EQ(design_size(s), 12u);
  EXPECT_EQ(design_point(s, 0), (std::vector<double>{35, 4}));
  EXPECT_EQ(design_point(s, 1), (std::vector<double>{35, 5.5}));
  EXPECT_EQ(design_point(s, 2), (std::vector<double>{35, 7}));
  EXPECT_EQ(design_point(s, 3), (std::vector<double>{40, 4}));
  EXPECT_EQ(design_point(s, 11), (std::vector<double>{50, 7}));
  EXPECT_THROW(design_point(s, 12), std::out_of_range);
}

TEST(SweepDesign, SobolPointsArePureAndInBounds) {
  const std::string text = R"(design: sobol
points: 16
design_seed: 7
parameters:
  - {path: "fingers[index].phalanges[0].length_mm", min: 35, max: 50}
  - {path: "fingers[thumb].base.spring.rate_nmm_per_rad", min: 2, max: 12}
metrics:
  - {metric: eta, config: [1, 2, 3]}
)";
  const SweepSpec s = parse_sweep_spec(text, "spec.yaml", model::default_hand());
  EXPECT_EQ(design_size(s), 16u);
  std::vector<double> first_dim;
  for (uint64_t i = 0; i < 16; ++i) {
    const auto v = design_point(s, i);
    EXPECT_EQ(v, design_point(s, i));  // no state between calls
    EXPECT_GE(v[0], 35);
    EXPECT_LT(v[0], 50);
    EXPECT_GE(v[1], 2);
    EXPECT_LT(v[1], 12);
    first_dim.push_back(v[0]);
  }
  // Low discrepancy: the 16 points spread over the 16 equal slices of the first range (at most
  // two in a slice; model::UnitCubeSampler's point i is Boost's Sobol' point i+1, which skips the
  // origin, so the first 2^m points are a balanced net only up to one point).
  std::vector<int> slices(16, 0);
  for (double x : first_dim) ++slices[static_cast<size_t>((x - 35) / 15 * 16)];
  int filled = 0;
  for (int c : slices) {
    EXPECT_LE(c, 2);
    filled += c > 0;
  }
  EXPECT_GE(filled, 15);
  // Another design seed is another design; the spec hash changes with it.
  const SweepSpec t = parse_sweep_spec(replace(text, "design_seed: 7", "design_seed: 8"),
                                       "spec.yaml", model::default_hand());
  EXPECT_NE(design_point(s, 3), design_point(t, 3));
  EXPECT_NE(spec_sha256(s), spec_sha256(t));
}

TEST(SweepSpec, HashIgnoresFormattingAndHandPath) {
  const SweepSpec a = parse_sweep_spec(kGrid, "a.yaml", model::default_hand());
  const SweepSpec b = parse_sweep_spec("# a comment\nhand: some/where.yaml\n" + kGrid, "b.yaml",
                                       model::default_hand());
  EXPECT_EQ(spec_sha256(a), spec_sha256(b));
  EXPECT_EQ(b.hand_file, "some/where.yaml");
  const SweepSpec c = parse_sweep_spec(replace(kGrid, "samples: 256", "samples: 512"), "c.yaml",
                                       model::default_hand());
  EXPECT_NE(spec_sha256(a), spec_sha256(c));
}

TEST(SweepPoint, InvalidHandIsRecordedNotThrown) {
  const std::string text = R"(design: grid
parameters:
  - {path: "fingers[index].phalanges[0].length_mm", min: -10, max: 46, steps: 2}
metrics:
  - {metric: eta, config: [1, 2], palm: adducted}
  - {metric: instances, config: [1, 2], palm: adducted}
samples: 256
)";
  SweepInput in;
  in.hand = model::default_hand();
  in.spec = parse_sweep_spec(text, "spec.yaml", in.hand);
  const PointRecord bad = evaluate_point(in, 0, 1);
  EXPECT_FALSE(bad.ok);
  EXPECT_EQ(bad.values, std::vector<double>{-10});
  EXPECT_NE(bad.reason.find("fingers[index].phalanges[0].length_mm"), std::string::npos)
      << bad.reason;
  EXPECT_NE(bad.reason.find("point 0"), std::string::npos) << bad.reason;
  ASSERT_EQ(bad.metrics.size(), 2u);
  EXPECT_FALSE(bad.metrics[0].has_value());
  const PointRecord good = evaluate_point(in, 1, 1);
  EXPECT_TRUE(good.ok) << good.reason;
  ASSERT_TRUE(good.metrics[0].has_value());
  ASSERT_TRUE(good.metrics[1].has_value());
  EXPECT_GE(*good.metrics[0], 0.0);
  // Thread count inside a point does not change its values.
  const PointRecord good2 = evaluate_point(in, 1, 2);
  EXPECT_EQ(good.metrics, good2.metrics);
}

TEST(SweepPoint, SharedFoldTableGivesTheSameValues) {
  const std::string text = R"(design: grid
parameters:
  - {path: "fingers[index].phalanges[0].length_mm", min: 40, max: 46, steps: 2}
metrics:
  - {metric: eta, config: [1, 2], palm: folding}
  - {metric: mssv, config: [1, 2], palm: folding}
samples: 256
)";
  SweepInput in;
  in.hand = model::default_hand();
  in.spec = parse_sweep_spec(text, "spec.yaml", in.hand);
  const auto table = shared_palm_table(in);
  ASSERT_TRUE(table.has_value());
  const PointRecord own = evaluate_point(in, 1);
  const PointRecord shared = evaluate_point(in, 1, 0, &*table);
  ASSERT_TRUE(own.ok) << own.reason;
  EXPECT_EQ(own.metrics, shared.metrics);
  // A palm parameter changes the table: every point computes its own.
  const std::string palm_text = R"(design: grid
parameters:
  - {path: palm.layer_offset_d_mm, min: 4, max: 7, steps: 2}
metrics:
  - {metric: eta, config: [1, 2], palm: folding}
)";
  in.spec = parse_sweep_spec(palm_text, "spec.yaml", in.hand);
  EXPECT_FALSE(shared_palm_table(in).has_value());
}

TEST(SweepShard, ParsesAndOwnsRoundRobin) {
  const Shard s = parse_shard("2/3");
  EXPECT_EQ(s.k, 2);
  EXPECT_EQ(s.n, 3);
  EXPECT_TRUE(shard_owns(s, 1));
  EXPECT_TRUE(shard_owns(s, 4));
  EXPECT_FALSE(shard_owns(s, 0));
  for (const char* bad : {"0/3", "4/3", "3", "a/b", "1/0", "1/3x", ""}) {
    EXPECT_THROW(parse_shard(bad), InputError) << bad;
  }
}

}  // namespace
