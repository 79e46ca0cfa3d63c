#pragma once
// Subcommand registry: every cli/<name>.cpp registers one subcommand by its path from the root
// ("hand", "hand export", "study sweep"), with its options, its setup and its run, through a
// static `Command` object, so adding a command edits no shared file. Static objects of different
// files are constructed in an unspecified order; main() builds the tree from the paths, parents
// before children (build_command_tree, cli/command_tree.hpp), so nothing depends on that order.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace foldhand::cli {

// `path`: the subcommand's words from the root, one space apart. `help_order`: its place among
// its siblings in `--help` (smaller first, ties by path); it says nothing about dependencies.
// `setup` receives the parent (the app for a top-level command, the parent subcommand
// otherwise), adds the subcommand named by the path's last word and sets its callback.
struct CommandSpec {
  std::string path;
  int help_order;
  std::function<void(CLI::App& parent)> setup;
};

std::vector<CommandSpec>& registry();

struct Command {
  Command(std::string path, int help_order, std::function<void(CLI::App& parent)> setup) {
    registry().push_back({std::move(path), help_order, std::move(setup)});
  }
};

// Output helpers shared by commands: stdout or a file written atomically.
void emit(const std::string& text, const std::string& out_path = "");

}  // namespace foldhand::cli
