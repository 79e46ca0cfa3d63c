// The README's commands table and the CLI agree: every command the table names answers --help,
// and every subcommand the CLI lists (top level and one level down) is in the table.
#include <gtest/gtest.h>

#include <regex>
#include <set>
#include <sstream>

#include "tests/support/cli_run.hpp"

namespace {

using foldhand::testing::run_cli;

// Subcommand names under "Subcommands:" in a --help text.
std::vector<std::string> subcommands(const std::string& help) {
  std::vector<std::string> out;
  const auto at = help.find("Subcommands:");
  if (at == std::string::npos) return out;
  std::istringstream in(help.substr(at));
  std::string line;
  std::getline(in, line);
  const std::regex row(R"(^  ([a-z0-9]+)\s)");
  std::smatch m;
  while (std::getline(in, line))
    if (std::regex_search(line, m, row)) out.push_back(m[1]);
  return out;
}

TEST(ReadmeCommands, TableAndHelpAgree) {
  const std::string readme =
      foldhand::testing::slurp(std::string(FOLDHAND_SOURCE_DIR) + "/README.md");
  const auto begin = readme.find("## Commands");
  ASSERT_NE(begin, std::string::npos);
  const std::string table = readme.substr(begin, readme.find("\n## ", begin + 1) - begin);
  // Commands the table names: `foldhand a b …` and the short `b …` forms after a comma
  // (`hand validate F`, `study merge DIR…`).
  std::set<std::string> named;
  // (`springs torsion\|extension` names both alternatives.)
  const std::regex cmd(R"(`(?:foldhand )?([a-z0-9]+)(?: ([a-z0-9|\\]+))?)");
  for (std::sregex_iterator it(table.begin(), table.end(), cmd), end; it != end; ++it) {
    const std::string a = (*it)[1];
    named.insert(a);
    std::string b = (*it)[2];
    for (size_t p = 0; p <= b.size();) {
      size_t q = b.find("\\|", p);
      if (q == std::string::npos) q = b.size();
      if (q > p) named.insert(a + " " + b.substr(p, q - p));
      p = q + 2;
    }
  }
  const auto top = run_cli("--help");
  ASSERT_EQ(top.status, 0);
  const auto subs = subcommands(top.out);
  ASSERT_GT(subs.size(), 10u);
  for (const auto& s : subs) {
    if (s == "version") continue;  // `--version` and `version` print one line
    EXPECT_TRUE(named.count(s)) << "README's commands table lacks `foldhand " << s << "`";
    const auto h = run_cli(s + " --help");
    EXPECT_EQ(h.status, 0) << s;
    for (const auto& t : subcommands(h.out)) {
      EXPECT_TRUE(named.count(s + " " + t))
          << "README's commands table lacks `foldhand " << s << " " << t << "`";
      EXPECT_EQ(run_cli(s + " " + t + " --help").status, 0) << s << " " << t;
    }
  }
}

}  // namespace
