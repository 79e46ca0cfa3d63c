// `foldhand study sweep` / `study merge` end to end through the built executable: shards merged
// equal one unsharded run byte for byte, resume recomputes only missing points, bad specs and
// mixed folders are refused with the reason.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "tests/support/cli_run.hpp"

namespace {

namespace fs = std::filesystem;

using CliRun = foldhand::testing::CliResult;  // exit status; stdout and stderr
using foldhand::testing::slurp;

using foldhand::testing::run_cli;

void spit(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// Per-process folder: ctest runs the tests of this file in parallel processes.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag)
      : path(fs::temp_directory_path() /
             ("foldhand_sweep_" + tag + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string operator/(const std::string& s) const { return (path / s).string(); }
};

// 6 grid points; index length −10 mm makes an invalid hand (points 0 and 1 fail). Adducted palm
// (no fold table) keeps a point to ~0.1 s; 4096 postures give a few grasp instances (~0.1 % of
// postures are grasps), so the compared numbers are not all zero.
const std::string kSpec = R"(design: grid
parameters:
  - {path: "fingers[index].phalanges[0].length_mm", min: -10, max: 50, steps: 3}
  - {path: "fingers[thumb].phalanges[1].length_mm", min: 28, max: 36, steps: 2}
metrics:
  - {metric: eta, config: [1, 2, 3], palm: adducted}
  - {metric: mssv, config: [1, 2, 3], palm: adducted}
  - {metric: instances, config: [1, 2], palm: adducted}
samples: 4096
seed: 3
)";

TEST(SweepCli, ShardsMergedEqualUnshardedRun) {
  TempDir t("shard");
  spit(t / "spec.yaml", kSpec);
  const CliRun full = run_cli("study sweep " + (t / "spec.yaml") + " --out " + (t / "full"));
  ASSERT_EQ(full.status, 0) << full.out;
  const std::string csv = slurp(t / "full/results.csv");

  // Three shards, each its own process and folder.
  for (int k = 1; k <= 3; ++k) {
    const std::string dir = t / ("s" + std::to_string(k));
    const CliRun r = run_cli("study sweep " + (t / "spec.yaml") + " --out " + dir + " --shard " +
                             std::to_string(k) + "/3");
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_FALSE(fs::exists(dir + "/results.csv")) << "a shard writes only its points";
    for (int i = 0; i < 6; ++i)
      EXPECT_EQ(fs::exists(dir + "/points/" + std::to_string(i) + ".json"), i % 3 == k - 1)
          << "shard " << k << " point " << i;
  }
  const CliRun m = run_cli("study merge " + (t / "s3") + " " + (t / "s1") + " " + (t / "s2") +
                           " --out " + (t / "merged"));
  ASSERT_EQ(m.status, 0) << m.out;
  EXPECT_EQ(slurp(t / "merged/results.csv"), csv);

  // The table itself: header with units in the paths, one row per point, failures recorded.
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line,
            "index,fingers[index].phalanges[0].length_mm,fingers[thumb].phalanges[1].length_mm,"
            "\"eta(1,2,3;U)\",\"mssv(1,2,3;U)\",\"instances(1,2;U)\",status,reason");
  int rows = 0, failed = 0, with_grasps = 0;
  while (std::getline(lines, line)) {
    ++rows;
    if (line.find(",failed,") != std::string::npos) {
      ++failed;
      EXPECT_EQ(line.rfind(std::to_string(rows - 1) + ",-10,", 0), 0u) << line;  // points 0, 1
      EXPECT_NE(line.find("fingers[index].phalanges[0].length_mm"), std::string::npos) << line;
    } else {
      EXPECT_NE(line.find(",ok,"), std::string::npos) << line;
      with_grasps += line.find(",0,ok,") == std::string::npos;  // instances(1,2;U) > 0
    }
  }
  EXPECT_EQ(rows, 6);
  EXPECT_EQ(failed, 2);
  EXPECT_GT(with_grasps, 0) << csv;
  for (const char* f : {"results.json", "report.md", "report.html", "hand.yaml",
                        "plots/eta_1_2_3_U.png", "plots/instances_1_2_U.png"})
    EXPECT_TRUE(fs::exists(t / ("merged/" + std::string(f)))) << f;
  EXPECT_NE(slurp(t / "merged/report.md").find("Failed points"), std::string::npos);
}

TEST(SweepCli, MergeRefusesMissingDuplicatedAndForeignPoints) {
  TempDir t("refuse");
  spit(t / "spec.yaml", kSpec);
  for (int k = 1; k <= 2; ++k)
    ASSERT_EQ(run_cli("study sweep " + (t / "spec.yaml") + " --out " +
                      (t / ("s" + std::to_string(k))) + " --shard " + std::to_string(k) + "/2")
                  .status,
              0);
  const CliRun missing = run_cli("study merge " + (t / "s1") + " --out " + (t / "m"));
  EXPECT_NE(missing.status, 0);
  EXPECT_NE(missing.out.find("3 of 6 points missing: 1, 3, 5"), std::string::npos) << missing.out;

  fs::copy_file(t / "s1/points/0.json", t / "s2/points/0.json");
  const CliRun dup =
      run_cli("study merge " + (t / "s1") + " " + (t / "s2") + " --out " + (t / "m"));
  EXPECT_NE(dup.status, 0);
  EXPECT_NE(dup.out.find("point 0 in " + (t / "s1") + " and " + (t / "s2")), std::string::npos)
      << dup.out;
  fs::remove(t / "s2/points/0.json");

  const CliRun twice =
      run_cli("study merge " + (t / "s1") + " " + (t / "s1") + " --out " + (t / "m"));
  EXPECT_NE(twice.status, 0);
  EXPECT_NE(twice.out.find("given twice"), std::string::npos) << twice.out;

  // A shard of another spec (another seed) is not mixed in.
  std::string other = kSpec;
  other.replace(other.find("seed: 3"), 7, "seed: 4");
  spit(t / "other.yaml", other);
  ASSERT_EQ(
      run_cli("study sweep " + (t / "other.yaml") + " --out " + (t / "o2") + " --shard 2/2").status,
      0);
  const CliRun foreign =
      run_cli("study merge " + (t / "s1") + " " + (t / "o2") + " --out " + (t / "m"));
  EXPECT_NE(foreign.status, 0);
  EXPECT_NE(foreign.out.find("spec_sha256"), std::string::npos) << foreign.out;
  EXPECT_NE(foreign.out.find("not the same sweep"), std::string::npos) << foreign.out;

  // The right pair merges.
  const CliRun ok = run_cli("study merge " + (t / "s1") + " " + (t / "s2") + " --out " + (t / "m"));
  EXPECT_EQ(ok.status, 0) << ok.out;
}

TEST(SweepCli, ResumeRecomputesOnlyMissingPoints) {
  TempDir t("resume");
  spit(t / "spec.yaml", kSpec);
  const std::string cmd = "study sweep " + (t / "spec.yaml") + " --out " + (t / "run");
  ASSERT_EQ(run_cli(cmd).status, 0);
  const std::string csv = slurp(t / "run/results.csv");
  std::map<int, fs::file_time_type> mtime;
  for (int i = 0; i < 6; ++i)
    mtime[i] = fs::last_write_time(t / ("run/points/" + std::to_string(i) + ".json"));
  fs::remove(t / "run/points/1.json");  // a failed point
  fs::remove(t / "run/points/4.json");  // an ok point
  fs::remove(t / "run/results.csv");

  const CliRun again = run_cli(cmd);
  ASSERT_EQ(again.status, 0) << again.out;
  EXPECT_NE(again.out.find("computed 2, resumed 4, failed 2 of 6"), std::string::npos) << again.out;
  for (int i : {0, 2, 3, 5})
    EXPECT_EQ(fs::last_write_time(t / ("run/points/" + std::to_string(i) + ".json")), mtime[i])
        << "point " << i << " was rewritten";
  EXPECT_EQ(slurp(t / "run/results.csv"), csv);

  // Nothing left to do: a third run computes nothing.
  const CliRun third = run_cli(cmd);
  EXPECT_NE(third.out.find("computed 0, resumed 6"), std::string::npos) << third.out;

  // The same folder with another spec is refused, and nothing in it changes.
  std::string other = kSpec;
  other.replace(other.find("samples: 4096"), 13, "samples: 2048");
  spit(t / "other.yaml", other);
  const CliRun mixed = run_cli("study sweep " + (t / "other.yaml") + " --out " + (t / "run"));
  EXPECT_NE(mixed.status, 0);
  EXPECT_NE(mixed.out.find("holds another sweep"), std::string::npos) << mixed.out;
  EXPECT_EQ(slurp(t / "run/results.csv"), csv);
}

TEST(SweepCli, BadSpecIsRefusedWithLineAndKey) {
  TempDir t("bad");
  std::string bad = kSpec;
  bad.replace(bad.find("fingers[thumb].phalanges[1]"), 27, "fingers[thumb].phalanx[1]");
  spit(t / "spec.yaml", bad);
  const CliRun r = run_cli("study sweep " + (t / "spec.yaml") + " --out " + (t / "run"));
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find(t / "spec.yaml:4: 'fingers[thumb].phalanx[1].length_mm'"), std::string::npos)
      << r.out;
  EXPECT_FALSE(fs::exists(t / "run")) << "nothing is written for a refused spec";
  const CliRun shard =
      run_cli("study sweep " + (t / "spec.yaml") + " --out " + (t / "run") + " --shard 4/3");
  EXPECT_EQ(shard.status, 2) << shard.out;
  EXPECT_NE(shard.out.find("--shard"), std::string::npos) << shard.out;
}

TEST(SweepCli, ExampleSpecIsValidAndDryRunWritesNothing) {
  // The example must stay in step with the hand file's keys; --dry-run checks it without running.
  const std::string spec = std::string(FOLDHAND_SOURCE_DIR) + "/examples/sweeps/index_length.yaml";
  TempDir t("example");
  const CliRun r =
      run_cli("study sweep " + spec + " --out " + (t / "run") + " --shard 2/5 --dry-run");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("12 design points, 3 in shard 2/5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\n1,35,5.5\n"), std::string::npos) << r.out;  // point 1: 35 mm, d 5.5 mm
  EXPECT_FALSE(fs::exists(t / "run"));
  // The in-hand example (thumb orientation on the tripod hand, in-hand metrics) likewise.
  const std::string ih = std::string(FOLDHAND_SOURCE_DIR) + "/examples/sweeps/inhand_thumb.yaml";
  const CliRun q = run_cli("study sweep " + ih + " --out " + (t / "ih") + " --dry-run");
  ASSERT_EQ(q.status, 0) << q.out;
  EXPECT_NE(q.out.find("9 design points"), std::string::npos) << q.out;
  EXPECT_FALSE(fs::exists(t / "ih"));
  // The fan-radius example: one shift parameter over the five finger bases, column named by it.
  const std::string fan =
      std::string(FOLDHAND_SOURCE_DIR) + "/examples/sweeps/inhand_fan_radius.yaml";
  const CliRun f = run_cli("study sweep " + fan + " --out " + (t / "fan") + " --dry-run");
  ASSERT_EQ(f.status, 0) << f.out;
  EXPECT_NE(f.out.find("13 design points"), std::string::npos) << f.out;
  EXPECT_NE(f.out.find("bases_y_shift_mm"), std::string::npos) << f.out;
  EXPECT_NE(f.out.find("\n9,-30\n"), std::string::npos) << f.out;
  EXPECT_FALSE(fs::exists(t / "fan"));
  // Every example spec stays valid against the hand file's keys.
  int examples = 0;
  for (const auto& e :
       fs::directory_iterator(std::string(FOLDHAND_SOURCE_DIR) + "/examples/sweeps")) {
    if (e.path().extension() != ".yaml") continue;
    ++examples;
    const CliRun d =
        run_cli("study sweep " + e.path().string() + " --out " + (t / "any") + " --dry-run");
    EXPECT_EQ(d.status, 0) << e.path() << "\n" << d.out;
    EXPECT_NE(d.out.find("design points"), std::string::npos) << d.out;
  }
  EXPECT_GE(examples, 4);
  EXPECT_FALSE(fs::exists(t / "any"));
}

}  // namespace
