// The subcommand tree is built from registered paths (cli/command_tree.hpp, issue 17 point 5):
// the result does not depend on the order the registrations arrive in, siblings follow their help
// order, and a registration that cannot be built is refused at start-up naming its path. Checked
// on registries built here, and on the real CLI's --help listings.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "../support/cli_run.hpp"
#include "cli/command_tree.hpp"

namespace foldhand::cli {
namespace {

// A setup that adds the subcommand `name` (and, inline, the given children of its own).
std::function<void(CLI::App&)> adds(const std::string& name,
                                    const std::vector<std::string>& inline_children = {}) {
  return [name, inline_children](CLI::App& parent) {
    CLI::App* c = parent.add_subcommand(name, "test command " + name);
    for (const auto& k : inline_children) c->add_subcommand(k, "inline " + k);
  };
}

std::vector<std::string> names(CLI::App& app) {
  std::vector<std::string> n;
  for (CLI::App* s : app.get_subcommands([](CLI::App*) { return true; }))
    n.push_back(s->get_name());
  return n;
}

// "a(b c(d))" for comparing whole trees.
std::string tree(CLI::App& app) {
  std::string t;
  for (CLI::App* s : app.get_subcommands([](CLI::App*) { return true; })) {
    t += (t.empty() ? "" : " ") + s->get_name();
    const std::string k = tree(*s);
    if (!k.empty()) t += "(" + k + ")";
  }
  return t;
}

std::vector<CommandSpec> cli_like() {
  return {{"hand", 20, adds("hand", {"show", "validate"})},
          {"hand export", 1, adds("export")},
          {"hand plot", 2, adds("plot")},
          {"study", 10, adds("study", {"paper"})},
          {"study sweep", 1, adds("sweep")},
          {"study merge", 2, adds("merge")},
          {"calibrate", 300, adds("calibrate", {"fit"})},
          {"calibrate fit extra", 1, adds("extra")},  // under a parent's inline subcommand
          {"version", 900, adds("version")}};
}

const std::string kTree =
    "study(paper sweep merge) hand(show validate export plot) calibrate(fit(extra)) version";

TEST(CommandTree, ParentsBeforeChildrenWhateverTheRegistrationOrder) {
  auto specs = cli_like();
  std::sort(specs.begin(), specs.end(),
            [](const CommandSpec& a, const CommandSpec& b) { return a.path < b.path; });
  do {
    CLI::App app;
    build_command_tree(app, specs);
    ASSERT_EQ(tree(app), kTree);
  } while (std::next_permutation(
      specs.begin(), specs.begin() + 5,  // all 120 orders of calibrate, its grandchild, hand, hand
                                         // export and hand plot
      [](const CommandSpec& a, const CommandSpec& b) { return a.path < b.path; }));
  std::reverse(specs.begin(), specs.end());
  CLI::App app;
  build_command_tree(app, specs);
  EXPECT_EQ(tree(app), kTree);
}

TEST(CommandTree, SiblingsInHelpOrderThenByPath) {
  CLI::App app;
  build_command_tree(app, {{"b", 5, adds("b")}, {"c", 1, adds("c")}, {"a", 5, adds("a")}});
  EXPECT_EQ(names(app), (std::vector<std::string>{"c", "a", "b"}));
}

// The message of the logic_error build_command_tree raises, or "" when it raises none.
std::string refusal(std::vector<CommandSpec> specs) {
  try {
    CLI::App app;
    build_command_tree(app, std::move(specs));
  } catch (const std::logic_error& e) {
    return e.what();
  }
  return "";
}

TEST(CommandTree, ChildOfAMissingParentIsRefusedNamingBoth) {
  EXPECT_EQ(refusal({{"hand export", 21, adds("export")}}),
            "subcommand 'hand export' is registered under 'hand', which is not a command");
  EXPECT_EQ(refusal({{"calibrate", 300, adds("calibrate", {"fit"})},
                     {"calibrate check now", 1, adds("now")}}),
            "subcommand 'calibrate check now' is registered under 'calibrate check', which is not "
            "a command");
}

TEST(CommandTree, OtherBadRegistrationsAreRefused) {
  EXPECT_EQ(refusal({{"hand", 1, adds("hand")}, {"hand", 2, adds("hand")}}),
            "subcommand 'hand' is registered twice");
  EXPECT_EQ(refusal({{"hand  export", 1, adds("export")}}),
            "subcommand path 'hand  export': expected words separated by single spaces");
  EXPECT_EQ(refusal({{"", 1, adds("x")}}),
            "subcommand path '': expected words separated by single spaces");
  EXPECT_EQ(refusal({{"palm", 1, adds("plam")}}),
            "subcommand 'palm': its setup added no subcommand 'palm'");
  // A registered child that the parent's own setup already added inline.
  EXPECT_NE(refusal({{"hand", 1, adds("hand", {"show"})}, {"hand show", 1, adds("show")}})
                .find("subcommand 'hand show': "),
            std::string::npos);
}

// The real CLI: --help lists the commands in their help order, registered children after the
// ones a parent adds itself.
std::vector<std::string> listed(const std::string& args) {
  const auto r = testing::run_cli(args + " --help");
  std::vector<std::string> n;
  const size_t at = r.out.find("\nSubcommands:\n");
  if (at == std::string::npos) return n;
  std::istringstream in(r.out.substr(at + 14));
  for (std::string line; std::getline(in, line) && !line.empty();) {
    std::istringstream w(line);
    std::string first;
    w >> first;
    n.push_back(first);
  }
  return n;
}

TEST(CommandTree, TheCliListsItsCommandsInHelpOrder) {
  EXPECT_EQ(listed(""),
            (std::vector<std::string>{"study", "hand", "palm", "workspace", "grasp", "table1",
                                      "benchmark", "optimize", "inhand", "calibrate", "quality",
                                      "springs", "firmware", "version"}));
  EXPECT_EQ(listed("study"), (std::vector<std::string>{"paper", "sweep", "merge"}));
  EXPECT_EQ(listed("hand"),
            (std::vector<std::string>{"show", "validate", "default", "export", "plot"}));
  EXPECT_EQ(listed("calibrate"),
            (std::vector<std::string>{"fit", "eval", "generate", "merge", "check"}));
}

}  // namespace
}  // namespace foldhand::cli
