// Replays the inputs the libFuzzer targets found (tests/fuzz_regressions/<target>/, one file an
// input) and the checked-in seed corpora (fuzz/corpus/<target>/) through the same contract checks
// the fuzz targets run (fuzz/contracts.hpp): each reader either refuses the bytes with an
// InputError naming file and line or key, or returns finite values that re-serialise to the same
// canonical bytes. Built by gcc with the ordinary suite: no clang or libFuzzer needed.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "fuzz/contracts.hpp"
#include "model/io/atomic_file.hpp"

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> files_under(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename().string().front() != '.') out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// Every input of `root`/<target>/ holds the contract; returns how many were replayed.
int replay(const fs::path& root) {
  int n = 0;
  for (const auto& [name, check] : foldhand::fuzz::targets()) {
    for (const auto& f : files_under(root / name)) {
      EXPECT_EQ(foldhand::fuzz::check(name, foldhand::io::read_file(f.string())), "")
          << "input " << f;
      ++n;
    }
  }
  return n;
}

}  // namespace

TEST(FuzzRegressions, EveryFoundInputHoldsTheContract) {
  const fs::path root = fs::path(FOLDHAND_SOURCE_DIR) / "tests" / "fuzz_regressions";
  ASSERT_TRUE(fs::exists(root)) << root;
  EXPECT_GT(replay(root), 0);
}

TEST(FuzzRegressions, EverySeedHoldsTheContract) {
  const fs::path root = fs::path(FOLDHAND_SOURCE_DIR) / "fuzz" / "corpus";
  // Every target has seeds, so each reader's accepting path is exercised too.
  for (const auto& [name, check] : foldhand::fuzz::targets())
    EXPECT_FALSE(files_under(root / name).empty()) << "no seeds for " << name;
  EXPECT_GT(replay(root), 0);
}

// The checks themselves catch what they promise to (so a passing replay means something).
TEST(FuzzRegressions, ChecksCatchBrokenPromises) {
  using foldhand::fuzz::check;
  // A refusal with file and line passes; garbage to every reader is refused or read, never thrown.
  EXPECT_EQ(check("contacts_csv", "x_m,y_m\n"), "");
  EXPECT_EQ(check("contacts_csv", "x_m,y_m,z_m,nx,ny,nz\n1,2,3,0,0,1\n"), "");
  EXPECT_EQ(check("calibration_json", "{"), "");
  // A violation is reported: an unknown target is an unexpected exception, not a pass.
  EXPECT_NE(check("no_such_target", ""), "");
  // Non-finite numbers are caught by the JSON walk the sweep checks use.
  nlohmann::ordered_json j = {{"a", {1.0, std::nan("")}}};
  EXPECT_THROW(foldhand::fuzz::require_finite_json(j, "j"), foldhand::fuzz::Violation);
  EXPECT_THROW(foldhand::fuzz::require_located(foldhand::InputError("no location")),
               foldhand::fuzz::Violation);
}

// Findings the contract alone does not see: a value accepted but changed on the way in.
TEST(FuzzRegressions, CalibrationIntegersOutOfRangeAreRefusedNotWrapped) {
  const std::string text = foldhand::io::read_file(
      std::string(FOLDHAND_SOURCE_DIR) +
      "/tests/fuzz_regressions/calibration_json/adc_bits_wraps_to_12.json");
  try {
    foldhand::calibrate::parse_calibration_json(text, "c.json");
    ADD_FAILURE() << "adc.bits 4294967308 accepted (read as 12)";
  } catch (const foldhand::InputError& e) {
    EXPECT_EQ(e.key(), "sensors[0].adc.bits") << e.what();
  }
}
