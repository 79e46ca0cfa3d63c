// `grasp --estimator refined` and `table1 --estimator refined` (model/grasp/grasp_workspace.hpp):
// the JSON names the estimator and its extra tests, MSSV, MVM and the instances are the plain
// run's, the grasp hull is not smaller (the refined P contains the plain one) and η ≤ 1, and a
// bad name is refused with the flag named. Run on the example variant
// examples/hands/fixed_palm_three_fingers.yaml (three fingers, fixed palm).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/cli_run.hpp"

using foldhand::testing::run_cli;

namespace {
const std::string kHand =
    std::string(FOLDHAND_SOURCE_DIR) + "/examples/hands/fixed_palm_three_fingers.yaml";
}

TEST(EstimatorFlag, GraspRefinedKeepsThePlainMeansAndSaysSo) {
  const std::string base = "grasp --hand " + kHand + " --config 1,2,3 --samples 16384 --json";
  const auto plain = run_cli(base, false);
  const auto refined = run_cli(base + " --estimator refined", false);
  ASSERT_EQ(plain.status, 0) << plain.out;
  ASSERT_EQ(refined.status, 0) << refined.out;
  const auto p = nlohmann::json::parse(plain.out), r = nlohmann::json::parse(refined.out);
  EXPECT_FALSE(p.contains("estimator"));
  EXPECT_EQ(r["estimator"], "refined");
  EXPECT_GT(r["tested"].get<uint64_t>(), r["samples"].get<uint64_t>());
  EXPECT_EQ(r["instances"], p["instances"]);
  EXPECT_EQ(r["mssv"], p["mssv"]);
  EXPECT_EQ(r["mvm"], p["mvm"]);
  EXPECT_GE(r["grasp_hull_m3"].get<double>(), p["grasp_hull_m3"].get<double>() * (1 - 1e-12));
  EXPECT_LE(r["eta"].get<double>(), 1.0);

  const auto bad = run_cli(base + " --estimator fancy");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.out.find("--estimator"), std::string::npos) << bad.out;
}

TEST(EstimatorFlag, Table1RecordsTheEstimatorPerCell) {
  const auto t =
      run_cli("table1 --hand " + kHand + " --samples 8192 --estimator refined --json", false);
  ASSERT_EQ(t.status, 0) << t.out;
  const auto j = nlohmann::json::parse(t.out);
  EXPECT_EQ(j["estimator"], "refined");
  int computed = 0;
  for (const auto& row : j["rows"])
    if (row.contains("eta")) {
      ++computed;
      EXPECT_EQ(row["estimator"], "refined");
      EXPECT_GE(row["tested"].get<uint64_t>(), row["samples"].get<uint64_t>());
    }
  EXPECT_GT(computed, 0);
}
