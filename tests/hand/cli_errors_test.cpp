// One error path (issue 14, item 5), through the built executable: every refusal — a hand file
// with an implausible number or ill-formed text, or a command line CLI11 rejects — prints
// `foldhand: error: …` and exits 2, while --help and --version still print and exit 0.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "model/hand/default_hand.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/io/utf8.hpp"
#include "tests/support/cli_run.hpp"

namespace fs = std::filesystem;
namespace fm = foldhand::model;
using foldhand::testing::run_cli;

namespace {

class CliErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("foldhand_cli_errors_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return "'" + p.string() + "'";
  }
  fs::path dir_;
};

// A refusal: exit 2, and the first line of stderr (stdout merged) is the one prefixed message.
void expect_refused(const std::string& args, const std::string& must_contain) {
  SCOPED_TRACE(args);
  const auto r = run_cli(args);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_EQ(r.out.rfind("foldhand: error: ", 0), 0u) << r.out;
  EXPECT_NE(r.out.find(must_contain), std::string::npos) << r.out;
  EXPECT_TRUE(foldhand::io::is_valid_utf8(r.out)) << r.out;
}

std::string default_with(const std::string& from, const std::string& to) {
  std::string t = fm::hand_to_yaml(fm::default_hand());
  const size_t at = t.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) t.replace(at, from.size(), to);
  return t;
}

TEST_F(CliErrors, ImplausibleLengthIsRefusedByEveryCommandThatReadsTheHand) {
  const std::string h = write("big.yaml", default_with("length_mm: 46\n", "length_mm: 1e308\n"));
  const std::string key = "'fingers[1].phalanges[0].length_mm': expected 1…500 mm, got 1e+308";
  expect_refused("hand validate " + h, key);
  expect_refused("hand show " + h + " --json", key);
  expect_refused("workspace --hand " + h + " --state fixed --samples 64", key);
  expect_refused("hand export " + h + " --format urdf --out '" + (dir_ / "h.urdf").string() + "'",
                 key);
  EXPECT_FALSE(fs::exists(dir_ / "h.urdf"));
}

TEST_F(CliErrors, NonUtf8NameIsRefusedWithItsKey) {
  const std::string h =
      write("u.yaml", default_with("\nname: ", std::string("\nname: \"bad \xff\xfe\" #")));
  for (const std::string& cmd :
       {"hand validate " + h, "hand show " + h + " --json", "hand export " + h + " --format mjcf",
        "hand export " + h + " --format urdf"})
    expect_refused(cmd, "'name': is not valid UTF-8 (byte 0xff");
}

TEST_F(CliErrors, CommandLineErrorsHaveThePrefixAndExitTwo) {
  // CLI11 used to exit 105 (bad value / missing file), 106 (missing option, no subcommand) or
  // 109 (unexpected arguments), without the prefix.
  const std::string out = "'" + (dir_ / "h.h").string() + "'";
  expect_refused("firmware --calib nothere.json --out " + out, "nothere.json");
  expect_refused("firmware --out " + out, "--calib is required");
  expect_refused("hand show --no-such-flag", "--no-such-flag");
  expect_refused("hand validate one.yaml two.yaml", "two.yaml");
  expect_refused("workspace --samples many", "--samples");
  expect_refused("no-such-command", "no-such-command");
  expect_refused("", "subcommand");
  EXPECT_FALSE(fs::exists(dir_ / "h.h"));
}

// A parser that is not the hand reader (here the sweep spec) may echo the bad bytes in its
// message; the CLI still prints well-formed UTF-8 and exits 2.
TEST_F(CliErrors, MessagesFromOtherParsersReachTheTerminalAsUtf8) {
  const std::string spec =
      write("s.yaml", std::string("design: grid\nparameters:\n  - {path: \"fingers[ind\xff"
                                  "ex].phalanges[0].length_mm\", min: 35, max: 50, steps: 2}\n"
                                  "metrics:\n  - {metric: eta, config: [1, 2, 3], palm: "
                                  "adducted}\nsamples: 64\nseed: 1\n"));
  expect_refused("study sweep " + spec + " --out '" + (dir_ / "sw").string() + "'", "\\xff");
}

TEST_F(CliErrors, HelpAndVersionStillExitZero) {
  for (const char* args :
       {"--help", "--version", "hand --help", "springs torsion --help", "firmware --help"}) {
    SCOPED_TRACE(args);
    const auto r = run_cli(args);
    EXPECT_EQ(r.status, 0) << r.out;
    EXPECT_EQ(r.out.find("foldhand: error"), std::string::npos) << r.out;
    EXPECT_FALSE(r.out.empty());
  }
  EXPECT_NE(run_cli("--version").out.find("foldhand "), std::string::npos);
}

TEST_F(CliErrors, FixedPalmExampleValidates) {
  const std::string p =
      std::string(FOLDHAND_SOURCE_DIR) + "/examples/hands/fixed_palm_three_fingers.yaml";
  const auto r = run_cli("hand validate '" + p + "'");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find(": ok (sha256 "), std::string::npos) << r.out;
  const auto j = run_cli("hand show '" + p + "' --json", false);
  EXPECT_EQ(j.status, 0);
  EXPECT_NE(j.out.find("\"hand_sha256\""), std::string::npos);
}

}  // namespace
