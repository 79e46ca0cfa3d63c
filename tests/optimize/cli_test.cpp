// `foldhand optimize` end to end: a tiny run with a palm variable (the fold table is re-solved per
// design) writes a valid optimised hand, result.json with the documented keys, a report and a
// plot; --resume on the finished run reproduces result.json; a bad spec exits 2 naming the key
// and writes nothing.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include <sstream>
#include "tests/support/cli_run.hpp"

namespace fs = std::filesystem;

namespace {

using foldhand::testing::slurp;
using CliRun = foldhand::testing::CliResult;

using foldhand::testing::run_cli;

fs::path scratch(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("foldhand_optcli_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

const char* kSpec = R"(variables:
  - {path: "fingers[index].phalanges[0].length_mm", min: 40, max: 50}
  - {path: "palm.layer_offset_d_mm", min: 4.5, max: 6}
objective:
  - {metric: eta, config: [1, 2, 3], palm: folding}
constraints:
  spring_stress: fingers
algorithm:
  global: GN_DIRECT_L
  local: LN_BOBYQA
  global_evaluations: 3
  local_evaluations: 3
sampling:
  samples: 2048
  replicates: 1
  palm_table_rows: 9
sizing:
  enabled: true
)";

TEST(OptimizeCli, TinyRunWritesAValidHandAndTheResult) {
  const fs::path d = scratch("run");
  std::ofstream(d / "spec.yaml") << kSpec;
  const CliRun r = run_cli("optimize " + (d / "spec.yaml").string() + " --out " +
                           (d / "out").string() + " --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(slurp(d / "out" / "result.json"));
  for (const char* k :
       {"version", "spec_sha256", "hand_sha256", "optimized_hand_sha256", "sampling", "variables",
        "objective_terms", "objective", "constraints_at_best", "sensitivities", "evaluations",
        "wall_s", "sizing", "holdout", "evaluation_cost"})
    EXPECT_TRUE(j.contains(k)) << k;
  // The hold-out re-evaluation: 4 sets (the default) of the run's 2048 postures, start and optimum.
  EXPECT_EQ(j["holdout"]["sets"], 4);
  EXPECT_EQ(j["holdout"]["samples"], 4 * 2048);
  EXPECT_EQ(j["holdout"]["start_objective"].size(), 4u);
  EXPECT_EQ(j["holdout"]["best_objective"].size(), 4u);
  EXPECT_NE(j["holdout"]["seed"], 1);
  EXPECT_EQ(j["evaluation_cost"]["postures"], 2048);  // one configuration of 2048 postures
  EXPECT_NE(slurp(d / "out" / "report.md").find("## Out of sample"), std::string::npos);
  EXPECT_NE(r.out.find("gain in sample"), std::string::npos) << r.out;  // stderr, merged
  EXPECT_GE(j["objective"]["best"].get<double>(), j["objective"]["start"].get<double>());
  EXPECT_EQ(j["sampling"]["seed"], 1);
  EXPECT_TRUE(fs::exists(d / "out" / "report.md"));
  EXPECT_TRUE(fs::exists(d / "out" / "report.html"));
  EXPECT_TRUE(fs::exists(d / "out" / "convergence.png"));
  EXPECT_TRUE(fs::exists(d / "out" / "journal.jsonl"));
  // The optimised hands are valid input to every command.
  const CliRun v = run_cli("hand validate " + (d / "out" / "optimized_hand.yaml").string());
  EXPECT_EQ(v.status, 0) << v.out;
  if (fs::exists(d / "out" / "optimized_sized_hand.yaml")) {
    const CliRun vs =
        run_cli("hand validate " + (d / "out" / "optimized_sized_hand.yaml").string());
    EXPECT_EQ(vs.status, 0) << vs.out;
  }
  // Resuming the finished run answers everything from the journal: the same result.
  auto strip = [](nlohmann::json x) {
    x.erase("wall_s");
    x.erase("replayed_from_journal");
    return x.dump();
  };
  const std::string first = strip(j);
  const CliRun again = run_cli("optimize " + (d / "spec.yaml").string() + " --out " +
                               (d / "out").string() + " --resume --json");
  ASSERT_EQ(again.status, 0) << again.out;
  const auto j2 = nlohmann::json::parse(slurp(d / "out" / "result.json"));
  EXPECT_EQ(strip(j2), first);
  EXPECT_EQ(j2["replayed_from_journal"], j["evaluations"]);
  fs::remove_all(d);
}

TEST(OptimizeCli, BadSpecExitsTwoNamingTheKeyAndWritesNothing) {
  const fs::path d = scratch("bad");
  std::string bad = kSpec;
  bad.replace(bad.find("layer_offset_d_mm"), 17, "layer_ofset_d_mm");
  std::ofstream(d / "spec.yaml") << bad;
  const CliRun r =
      run_cli("optimize " + (d / "spec.yaml").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("spec.yaml:3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("palm.layer_ofset_d_mm"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "out" / "result.json"));
  fs::remove_all(d);
}

}  // namespace
