// `foldhand study paper --quick`: the report folder holds every section the issue lists (the three
// reachable workspaces, the grasping workspace, volumes, Table I beside the paper with its trends,
// the fold table, in-hand rotation beside Table III, provenance), and a second run resumes every
// section from the cache with the identical results.json.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include <sstream>
#include "tests/support/cli_run.hpp"
#include "tests/support/variant_hands.hpp"

#include "model/hand/default_hand.hpp"
#include "model/hand/hand_yaml.hpp"

namespace fs = std::filesystem;

namespace {

using foldhand::testing::slurp;
using CliRun = foldhand::testing::CliResult;

using foldhand::testing::run_cli;

TEST(PaperStudy, QuickReportHasEverySectionAndResumesFromTheCache) {
  const fs::path d = fs::temp_directory_path() / ("foldhand_study_" + std::to_string(getpid()));
  fs::remove_all(d);
  const CliRun a = run_cli("study paper --quick --out " + d.string());
  ASSERT_EQ(a.status, 0) << a.out;
  for (const char* f : {"report.md", "report.html", "results.json", "workspace_fixed.png",
                        "workspace_compliant.png", "workspace_folding.png",
                        "grasping_workspace.png", "hand.yaml", "hand.urdf", "hand.mjcf.xml"})
    EXPECT_TRUE(fs::exists(d / f)) << f;
  // The model files are the analysed hand: its YAML reads back to the recorded hash, the exports
  // carry it in their headers and the MJCF has the palm's one servo.
  EXPECT_EQ(foldhand::model::canonical_hand_sha256(
                foldhand::model::load_hand_file((d / "hand.yaml").string())),
            foldhand::model::canonical_hand_sha256(foldhand::model::default_hand()));
  EXPECT_NE(slurp(d / "hand.urdf").find("<robot name="), std::string::npos);
  EXPECT_NE(slurp(d / "hand.mjcf.xml").find("joint2=\"palm_servo\""), std::string::npos);
  const std::string md = slurp(d / "report.md");
  for (const char* h : {"Reachable workspace (Fig. 3b–d)", "Palm fold table", "Table I",
                        "Grasping workspace (Fig. 3e)", "Grasp benchmark: Table II (MuJoCo)",
                        "In-hand rotation (Sec. III.C, Table III)", "Model files", "Provenance"})
    EXPECT_NE(md.find(h), std::string::npos) << h;
  const auto j = nlohmann::json::parse(slurp(d / "results.json"));
  EXPECT_EQ(j["hand_sha256"],
            foldhand::model::canonical_hand_sha256(foldhand::model::default_hand()));
  EXPECT_EQ(j["seed"], 1);
  for (const char* s : {"fixed", "compliant", "folding"}) EXPECT_TRUE(j["workspace"].contains(s));
  ASSERT_EQ(j["table1"].size(), 10u);  // five configurations, U and F
  for (const auto& row : j["table1"]) {
    EXPECT_GE(row["eta"].get<double>(), 0.0);
    EXPECT_LE(row["eta"].get<double>(), 1.0);
    EXPECT_GT(row["paper"]["mssv"].get<double>(), 0.0);
  }
  ASSERT_EQ(j["table1_trends"].size(), 5u);
  for (const auto& t : j["table1_trends"])
    EXPECT_NE(t["verdict"].get<std::string>(), "n/a") << t.dump();  // every cell exists here
  EXPECT_FALSE(fs::exists(d.string() + ".partial"));                // put in place whole
  EXPECT_GT(j["grasping_workspace"]["points"].get<int>(), 0);
  ASSERT_EQ(j["inhand"].size(), 3u);  // Table III's three objects
  EXPECT_EQ(j["inhand"][0]["paper_rotation_deg"].get<double>(), 25.1);

  // Resume: every section from the cache, the same results.
  const CliRun b = run_cli("study paper --quick --out " + d.string());
  ASSERT_EQ(b.status, 0) << b.out;
  for (const char* s : {"workspace fixed: cached", "palm table: cached", "Table I: cached",
                        "Fig. 3e: cached", "Table II benchmark: cached", "in-hand rotation: cached",
                        "model files: cached", "hand figure: cached"})
    EXPECT_NE(b.out.find(s), std::string::npos) << s << "\n" << b.out;
  EXPECT_EQ(nlohmann::json::parse(slurp(d / "results.json")), j);
  fs::remove_all(d);
}

// On a hand with a tripod grasp (the tripod-thumb example) the in-hand section also plots its
// steps; a report whose plot has gone is not served from the cache without it.
TEST(PaperStudy, InHandSectionPlotsTheSimulatedSpheres) {
  const fs::path d =
      fs::temp_directory_path() / ("foldhand_study_tripod_" + std::to_string(getpid()));
  fs::remove_all(d);
  const std::string cmd = "study paper --quick --hand " + std::string(FOLDHAND_SOURCE_DIR) +
                          "/examples/hands/tripod_thumb.yaml --out " + d.string();
  const CliRun a = run_cli(cmd);
  ASSERT_EQ(a.status, 0) << a.out;
  ASSERT_TRUE(fs::exists(d / "inhand.png"));
  EXPECT_NE(slurp(d / "report.md").find("](inhand.png)"), std::string::npos);
  const auto j = nlohmann::json::parse(slurp(d / "results.json"));
  ASSERT_EQ(j["inhand"].size(), 3u);
  EXPECT_TRUE(j["inhand"][0]["simulated"].get<bool>());  // the 65 mm sphere is grasped
  // Not every run reaches the end here, so the trend is judged at the furthest sub-step every
  // grasped object held: recomputed from the rows' own paths (the second route), and the turn
  // centre is reported for each grasped row.
  std::vector<nlohmann::json> held;
  for (const auto& r : j["inhand"])
    if (r["simulated"].get<bool>()) {
      held.push_back(r);
      EXPECT_FALSE(r["rotation_centre"].is_null()) << r["object"];
    }
  ASSERT_GE(held.size(), 2u);
  size_t common = SIZE_MAX;
  for (const auto& r : held) common = std::min(common, r["path"].size() - 1);
  const auto& trend = j["inhand_partial_trend"];
  EXPECT_EQ(trend["objects"].get<size_t>(), held.size());
  EXPECT_EQ(trend["palm_fraction"], held[0]["path"][common]["palm_fraction"]);
  bool falls = true, grows = true;
  for (size_t i = 1; i < held.size(); ++i) {
    const auto &a = held[i - 1]["path"][common], &b = held[i]["path"][common];
    falls = falls &&
            std::abs(b["rotation_deg"].get<double>()) < std::abs(a["rotation_deg"].get<double>());
    grows = grows && b["translation_mm"].get<double>() > a["translation_mm"].get<double>();
  }
  EXPECT_EQ(trend["rotation_falls_with_size"].get<bool>(), falls);
  EXPECT_EQ(trend["translation_grows_with_size"].get<bool>(), grows);
  EXPECT_NE(slurp(d / "report.md").find("the furthest palm sub-step all of them held"),
            std::string::npos);
  fs::remove(d / "inhand.png");
  const CliRun b = run_cli(cmd);
  ASSERT_EQ(b.status, 0) << b.out;
  EXPECT_EQ(b.out.find("in-hand rotation: cached"), std::string::npos) << b.out;
  EXPECT_TRUE(fs::exists(d / "inhand.png"));
  EXPECT_EQ(nlohmann::json::parse(slurp(d / "results.json"))["inhand"], j["inhand"]);
  fs::remove_all(d);
}

// Any hand: the study finishes on a three-finger hand; the paper's rows it cannot have are n/a
// with the reason, and the in-hand section applies (thumb, index, middle on a folding palm).
TEST(PaperStudy, RunsOnAThreeFingerHandWithTheRowsItLacksNotApplicable) {
  const fs::path d =
      fs::temp_directory_path() / ("foldhand_study_three_" + std::to_string(getpid()));
  fs::remove_all(d);
  const std::string hand =
      foldhand::testing::write_variant(foldhand::testing::variant_three_fingers(), "study_three");
  const CliRun a = run_cli("study paper --quick --samples 2048 --grasp-samples 2048 --hand " +
                           hand + " --out " + d.string());
  ASSERT_EQ(a.status, 0) << a.out;
  const auto j = nlohmann::json::parse(slurp(d / "results.json"));
  int applicable = 0;
  for (const auto& c : j["table1"]) {
    if (c["applicable"].get<bool>()) {
      ++applicable;
      EXPECT_EQ(c["fingers"], nlohmann::json::array({"thumb", "index", "middle"}));
    } else {
      EXPECT_NE(c["reason"].get<std::string>().find("no finger named"), std::string::npos);
    }
  }
  EXPECT_EQ(applicable, 2);  // (1,2,3) U and F: the only paper row of thumb, index, middle
  // One configuration: "more fingers" has nothing to compare.
  for (const auto& t : j["table1_trends"]) {
    if (t["claim"].get<std::string>().find("more fingers") != std::string::npos) {
      EXPECT_EQ(t["verdict"], "n/a");
    }
  }
  EXPECT_NE(slurp(d / "report.md").find("n/a: the hand has no finger named"), std::string::npos);
  fs::remove_all(d);
}

// Nothing half-written: a study that fails part-way (gnuplot not on PATH, so the first plot
// fails) leaves no report folder, only DIR.partial with the finished sections' cache; the next
// run resumes from it and puts the folder in place.
TEST(PaperStudy, AFailedRunLeavesNoReportFolderAndTheNextResumes) {
  const fs::path d =
      fs::temp_directory_path() / ("foldhand_study_fail_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::remove_all(d.string() + ".partial");
  const std::string args =
      "study paper --quick --samples 1024 --grasp-samples 1024 --out " + d.string();
  const std::string cmd =
      std::string("env PATH=/nonexistent '") + FOLDHAND_CLI + "' " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[4096];
  std::string out;
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int st = pclose(p);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_NE(WEXITSTATUS(st), 0) << out;
  EXPECT_NE(out.find("foldhand: error:"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(d)) << "a failed run left " << d;
  ASSERT_TRUE(fs::exists(d.string() + ".partial/cache"));
  const CliRun c = run_cli(args);
  ASSERT_EQ(c.status, 0) << c.out;
  EXPECT_TRUE(fs::exists(d / "report.md"));
  EXPECT_FALSE(fs::exists(d.string() + ".partial"));
  fs::remove_all(d);
}

// A fixed palm (no palm servo): the study finishes, the folding parts say why they do not apply.
TEST(PaperStudy, RunsOnAFixedPalmAndSaysWhatDoesNotApply) {
  const fs::path d =
      fs::temp_directory_path() / ("foldhand_study_fixed_" + std::to_string(getpid()));
  fs::remove_all(d);
  const std::string hand =
      foldhand::testing::write_variant(foldhand::testing::variant_fixed_palm(), "study_fixed");
  const CliRun a = run_cli("study paper --quick --samples 2048 --grasp-samples 2048 --hand " +
                           hand + " --out " + d.string());
  ASSERT_EQ(a.status, 0) << a.out;
  const auto j = nlohmann::json::parse(slurp(d / "results.json"));
  EXPECT_FALSE(j["workspace"].contains("folding"));
  EXPECT_FALSE(j["palm"]["applicable"].get<bool>());
  EXPECT_FALSE(j["inhand"]["applicable"].get<bool>());
  for (const auto& c : j["table1"]) {
    if (c["palm"] == "folding") {
      EXPECT_FALSE(c["applicable"].get<bool>());
    }
  }
  const std::string md = slurp(d / "report.md");
  EXPECT_NE(md.find("does not fold"), std::string::npos);
  EXPECT_TRUE(fs::exists(d / "hand.mjcf.xml"));
  fs::remove_all(d);
}

}  // namespace
