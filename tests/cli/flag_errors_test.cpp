// Library errors name the library's keys and the CLI names the flags (issue 17, point 5;
// cli/flag_errors.hpp). Oracle: the message of the same error before the renaming, and the flag
// each subcommand declares for the option; the library's own message carries no flag name.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "calibrate/merge.hpp"
#include "cli/flag_errors.hpp"
#include "firmware_params/firmware_params.hpp"
#include "model/hand/default_hand.hpp"
#include "tests/support/cli_run.hpp"

using foldhand::InputError;
using foldhand::testing::run_cli;

TEST(FlagErrors, TheKeyIsRenamedAndTheMessageKept) {
  const InputError lib("", 0, "palm_rows", "expected 2…256 rows");
  const InputError cli = foldhand::cli::with_flag_name(lib, {{"palm_rows", "--palm-rows"}});
  EXPECT_EQ(cli.key(), "--palm-rows");
  EXPECT_STREQ(cli.what(), "<input>: '--palm-rows': expected 2…256 rows");
  // A key the subcommand did not map, or an error about a file, passes unchanged.
  EXPECT_STREQ(foldhand::cli::with_flag_name(lib, {{"rows", "--rows"}}).what(), lib.what());
  const InputError file("hand.yaml", 3, "palm_rows", "x");
  EXPECT_STREQ(foldhand::cli::with_flag_name(file, {{"palm_rows", "--palm-rows"}}).what(),
               file.what());
  EXPECT_THROW(
      foldhand::cli::with_flag_names({{"palm_rows", "--palm-rows"}}, [&]() -> int { throw lib; }),
      InputError);
  EXPECT_EQ(foldhand::cli::with_flag_names({}, [] { return 7; }), 7);
}

TEST(FlagErrors, LibrariesNameTheirKeysAndTheCliItsFlags) {
  // Library: the option's field.
  foldhand::calibrate::MergeOptions stray;
  stray.prefer = {"nowhere.json"};
  try {
    foldhand::calibrate::MergeInput a;
    a.source = "a.json";
    foldhand::calibrate::merge_calibrations({a}, stray);
    ADD_FAILURE() << "a preferred file that is not merged was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "prefer");
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
  }
  // CLI: the flag, on three subcommands.
  const auto shard = run_cli("study sweep " + std::string(FOLDHAND_SOURCE_DIR) +
                             "/examples/sweeps/index_length.yaml --shard 3/2 --dry-run");
  EXPECT_EQ(shard.status, 2);
  EXPECT_NE(shard.out.find("'--shard': expected 1 ≤ K ≤ N"), std::string::npos) << shard.out;
  const auto date =
      run_cli("calibrate fit " + std::string(FOLDHAND_SOURCE_DIR) +
              "/calibrate/examples/instron_n_comma.csv --date 2026-13-45 --out " + "/dev/null");
  EXPECT_EQ(date.status, 2);
  EXPECT_NE(date.out.find("'--date': expected the day"), std::string::npos) << date.out;
  const auto none = run_cli("calibrate fit --out /dev/null");
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.out.find("'LOG': no input"), std::string::npos) << none.out;
}
