// The model commands end to end, through the built executable.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/cli_run.hpp"

namespace {

using CliRun = foldhand::testing::CliResult;

// stdout only: the JSON is compared byte for byte.
CliRun run(const std::string& args) {
  return foldhand::testing::run_cli(args, false);
}

}  // namespace

TEST(WorkspaceCli, SameSeedGivesByteIdenticalJson) {
  const std::string args = "workspace --state folding --samples 4096 --seed 7 --json";
  const CliRun a = run(args), b = run(args),
               c = run("workspace --state folding --samples 4096 --seed 8 --json");
  ASSERT_EQ(a.status, 0);
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(a.out, c.out);
  const auto j = nlohmann::json::parse(a.out);
  for (const char* key : {"state", "samples", "seed", "sampler", "hull_volume_m3",
                          "voxel_volume_m3", "fingers", "hand_sha256", "version"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["state"], "folding");
  EXPECT_EQ(j["seed"], 7);
  EXPECT_EQ(j["samples"], 4096);
  EXPECT_EQ(j["fingers"].size(), 5u);
  EXPECT_GT(j["hull_volume_m3"].get<double>(), 0.0);
}

TEST(WorkspaceCli, WritesPlyAndRejectsBadState) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("foldhand_cli_ws_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto ply = (dir / "ws.ply").string();
  ASSERT_EQ(run("workspace --state compliant --samples 1024 --ply " + ply).status, 0);
  const std::string head = [&] {
    FILE* f = std::fopen(ply.c_str(), "r");
    char b[64] = {0};
    if (f) {
      (void)std::fread(b, 1, 63, f);
      std::fclose(f);
    }
    return std::string(b);
  }();
  EXPECT_EQ(head.rfind("ply\nformat ascii 1.0\n", 0), 0u);
  EXPECT_NE(run("workspace --state sideways").status, 0);
}

TEST(PalmCli, JsonTableIsMonotoneInServoAngle) {
  const CliRun r = run("palm --json --rows 9");
  ASSERT_EQ(r.status, 0);
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 9u);
  double prev = -1;
  for (const auto& row : j["rows"]) {
    EXPECT_GT(row["servo_angle_deg"].get<double>(), prev);
    prev = row["servo_angle_deg"].get<double>();
    EXPECT_GE(row["servo_torque_nm"].get<double>(), 0.0);
  }
  EXPECT_NEAR(j["rows"][8]["frame_angles_deg"]["thumb"].get<double>(), 39.0, 1e-4);
}
