// The `foldhand hand` subcommands, run as a user would: through the built executable.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include "tests/support/cli_run.hpp"

#include <algorithm>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "model/hand/default_hand.hpp"
#include "model/hand/hand_yaml.hpp"

namespace fs = std::filesystem;
namespace fm = foldhand::model;

namespace {

struct CliResult {
  int status;
  std::string out;
};

// Runs `foldhand ARGS`; stdout (and stderr when merge) captured.
CliResult run(const std::string& args, bool merge = false) {
  const auto r = foldhand::testing::run_cli(args, merge);
  return {r.status, r.out};
}

using foldhand::testing::slurp;

class HandCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("foldhand_hand_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string q(const fs::path& p) const { return "'" + p.string() + "'"; }
  fs::path dir_;
};

TEST_F(HandCli, DefaultOutputValidates) {
  const fs::path file = dir_ / "my_hand.yaml";
  ASSERT_EQ(std::system(("'" + std::string(FOLDHAND_CLI) + "' hand default > " + q(file)).c_str()),
            0);
  const std::string yaml = slurp(file);
  EXPECT_EQ(yaml, fm::hand_to_yaml(fm::default_hand()));
  const CliResult v = run("hand validate " + q(file));
  EXPECT_EQ(v.status, 0);
  EXPECT_EQ(v.out, file.string() + ": ok (sha256 " + fm::canonical_hand_sha256(fm::default_hand()) +
                       ")\n");
}

TEST_F(HandCli, DefaultOutFileEqualsStdout) {
  const fs::path file = dir_ / "out.yaml";
  const CliResult r = run("hand default --out " + q(file));
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(slurp(file), run("hand default").out);
}

TEST_F(HandCli, ValidateBrokenFileExitsNonZeroWithFileAndLine) {
  std::string yaml = fm::hand_to_yaml(fm::default_hand());
  const size_t at = yaml.find("length_mm: 46");
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, 13, "length_mm: -46");
  const int line = 1 + static_cast<int>(std::count(yaml.begin(), yaml.begin() + at, '\n'));
  const fs::path file = dir_ / "broken.yaml";
  std::ofstream(file) << yaml;
  const CliResult r = run("hand validate " + q(file), true);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("foldhand: error: " + file.string() + ":" + std::to_string(line) +
                       ": 'fingers[1].phalanges[0].length_mm'"),
            std::string::npos)
      << r.out;
}

TEST_F(HandCli, ValidateMissingFileFails) {
  const CliResult r = run("hand validate " + q(dir_ / "nope.yaml"), true);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("nope.yaml"), std::string::npos) << r.out;
}

TEST_F(HandCli, ShowSummarisesAndJsonParses) {
  const CliResult s = run("hand show");
  EXPECT_EQ(s.status, 0);
  const std::string sha = fm::canonical_hand_sha256(fm::default_hand());
  EXPECT_NE(s.out.find(sha), std::string::npos);
  EXPECT_NE(s.out.find("fingers: 5"), std::string::npos) << s.out;
  EXPECT_NE(s.out.find("6 N·mm/rad"), std::string::npos) << s.out;  // 5.999 at 4 digits
  const fs::path file = dir_ / "h.yaml";
  run("hand default --out " + q(file));
  const CliResult j = run("hand show " + q(file) + " --json");
  EXPECT_EQ(j.status, 0);
  const auto doc = nlohmann::json::parse(j.out);
  EXPECT_EQ(doc.at("hand_sha256").get<std::string>(), sha);
  EXPECT_EQ(doc.at("fingers").size(), 5u);
  EXPECT_NEAR(doc.at("resolved").at("finger_base_rates_nmm_per_rad").at(0).get<double>(), 6.0,
              0.06);
}

}  // namespace
