// Golden outputs (issue 17): the commands of tests/golden/commands.txt, run with the built CLI in
// a scratch copy of tests/golden/inputs/, must write exactly the bytes of tests/golden/expected/,
// which the unchanged baseline binary wrote (tests/golden/README.md). The oracle is that earlier
// binary, independent of the code under test: a refactor that moves any number, any key order or
// any formatting fails here, with the first differing line.
//
// Normalisation: none. Every output was checked to be free of what legitimately varies between
// builds or runs (no dates but input dates, no absolute paths, no wall times; stderr, where the
// progress and elapsed times go, is not compared). The tool version string is in the outputs and
// is compared too: it changes only in a commit that bumps it, which regenerates the golden files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "../support/cli_run.hpp"

namespace foldhand::testing {
namespace {

namespace fs = std::filesystem;

const fs::path kGolden = fs::path(FOLDHAND_SOURCE_DIR) / "tests" / "golden";

struct GoldenCommand {
  int line = 0;
  std::string args;                // the CLI arguments, plain words
  bool to_stdout = false;          // `ARGS > FILE`: stdout is the one file
  std::vector<std::string> files;  // golden files, relative to expected/ and to the scratch folder
  std::string error;               // a malformed line: reported by the test of that line
};

std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> w;
  for (std::string x; in >> x;) w.push_back(x);
  return w;
}

// How gtest names a failing command (instead of its bytes).
void PrintTo(const GoldenCommand& c, std::ostream* os) {
  *os << "commands.txt:" << c.line << ": foldhand " << c.args;
}

// commands.txt, parsed the way scripts/regen-golden parses it.
std::vector<GoldenCommand> load_commands() {
  std::vector<GoldenCommand> cmds;
  std::istringstream in(slurp(kGolden / "commands.txt"));
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    GoldenCommand c;
    c.line = n;
    const size_t gt = line.find(" > "), semi = line.find(" ; ");
    if (gt != std::string::npos) {
      c.args = line.substr(0, gt);
      c.to_stdout = true;
      c.files = words(line.substr(gt + 3));
      if (c.files.size() != 1) c.error = "'ARGS > FILE' names one file";
    } else if (semi != std::string::npos) {
      c.args = line.substr(0, semi);
      c.files = words(line.substr(semi + 3));
      if (c.files.empty()) c.error = "'ARGS ; FILE...' names no file";
    } else {
      c.error = "expected 'ARGS > FILE' or 'ARGS ; FILE...'";
    }
    // The bash script splits on blanks and the test hands the line to a shell: both agree only
    // on plain words.
    if (c.args.find_first_of("'\"\\$`|&;<>(){}*?~") != std::string::npos)
      c.error = "arguments must be plain words (no quotes or shell syntax)";
    cmds.push_back(c);
  }
  if (cmds.empty()) {
    GoldenCommand c;
    c.error = "no commands in " + (kGolden / "commands.txt").string();
    cmds.push_back(c);
  }
  return cmds;
}

// "1-based line N: expected «…» / actual «…»" for the first line where the two texts differ.
std::string first_difference(const std::string& want, const std::string& got) {
  std::istringstream a(want), b(got);
  std::string la, lb;
  for (int n = 1;; ++n) {
    const bool ha = static_cast<bool>(std::getline(a, la)),
               hb = static_cast<bool>(std::getline(b, lb));
    if (!ha && !hb) break;
    if (ha != hb || la != lb) {
      auto cut = [](const std::string& s) { return s.size() > 400 ? s.substr(0, 400) + "…" : s; };
      return "first difference at line " + std::to_string(n) +
             ":\n  expected: " + (ha ? cut(la) : "<end of file>") +
             "\n  actual:   " + (hb ? cut(lb) : "<end of file>");
    }
  }
  return "the files differ only in the final newline";
}

// The binary under test: build/foldhand, or FOLDHAND_GOLDEN_CLI when set (to check another
// build, e.g. the baseline binary itself, or one built with a deliberately perturbed constant).
std::string cli() {
  const char* e = std::getenv("FOLDHAND_GOLDEN_CLI");
  return e && *e ? e : FOLDHAND_CLI;
}

class Golden : public ::testing::TestWithParam<GoldenCommand> {};

TEST_P(Golden, OutputsAreByteIdentical) {
  const GoldenCommand& c = GetParam();
  ASSERT_TRUE(c.error.empty()) << "commands.txt:" << c.line << ": " << c.error;
  const std::string tag = "golden_" + std::to_string(c.line);
  const fs::path dir = scratch_dir(tag);
  fs::copy(kGolden / "inputs", dir, fs::copy_options::recursive);
  const fs::path log = dir.string() + ".log";
  const std::string out = c.to_stdout ? c.files.front() : dir.string() + ".out";
  const std::string cmd = "cd '" + dir.string() + "' && '" + cli() + "' " + c.args + " > '" + out +
                          "' 2> '" + log.string() + "'";
  const int st = std::system(cmd.c_str());
  const bool ok = WIFEXITED(st) && WEXITSTATUS(st) == 0;
  ASSERT_TRUE(ok) << cli() << " " << c.args << " (in " << dir << ") exited with status "
                  << (WIFEXITED(st) ? WEXITSTATUS(st) : -1) << ":\n"
                  << slurp(log);
  bool all_same = true;
  for (const auto& f : c.files) {
    const fs::path want = kGolden / "expected" / f, got = dir / f;
    ASSERT_TRUE(fs::exists(want)) << want << " missing: run scripts/regen-golden " << f;
    ASSERT_TRUE(fs::exists(got)) << "foldhand " << c.args << " did not write " << f;
    const std::string a = slurp(want), b = slurp(got);
    if (a != b) {
      all_same = false;
      ADD_FAILURE() << f << " differs from tests/golden/expected/" << f << " (" << b.size()
                    << " bytes, expected " << a.size() << "; output kept in " << got
                    << ") for `foldhand " << c.args << "`\n"
                    << first_difference(a, b);
    }
  }
  if (all_same) {
    fs::remove_all(dir);
    fs::remove(log);
    fs::remove(dir.string() + ".out");
  }
}

std::string test_name(const ::testing::TestParamInfo<GoldenCommand>& info) {
  std::string s = info.param.files.empty() ? "line" + std::to_string(info.param.line)
                                           : info.param.files.front();
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

INSTANTIATE_TEST_SUITE_P(Commands, Golden, ::testing::ValuesIn(load_commands()), test_name);

// Every file under expected/ is written by some command: a golden file nothing checks any more
// would pass silently.
TEST(GoldenFiles, EveryExpectedFileHasItsCommand) {
  std::set<std::string> named;
  for (const auto& c : load_commands()) named.insert(c.files.begin(), c.files.end());
  for (const auto& e : fs::recursive_directory_iterator(kGolden / "expected")) {
    if (e.is_regular_file()) {
      EXPECT_TRUE(named.count(fs::relative(e.path(), kGolden / "expected").generic_string()))
          << e.path() << " is named by no line of commands.txt";
    }
  }
}

// The comparison itself, on texts whose first difference is known.
TEST(GoldenFiles, FirstDifferenceNamesTheLine) {
  EXPECT_NE(
      first_difference("a\nb\nc\n", "a\nB\nc\n").find("line 2:\n  expected: b\n  actual:   B"),
      std::string::npos);
  EXPECT_NE(first_difference("a\n", "a\nextra\n").find("line 2:\n  expected: <end of file>"),
            std::string::npos);
}

}  // namespace
}  // namespace foldhand::testing
