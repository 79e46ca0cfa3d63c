#pragma once
// Subcommand registry: every cli/<name>.cpp registers one top-level subcommand (its options, its
// setup, its run) through a static `Command` object, so adding a command edits no shared file.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace foldhand::cli {

// `setup` adds a subcommand to the app and sets its callback. `order` sorts `--help`.
struct CommandSpec {
  int order;
  std::function<void(CLI::App&)> setup;
};

std::vector<CommandSpec>& registry();

struct Command {
  Command(int order, std::function<void(CLI::App&)> setup) {
    registry().push_back({order, std::move(setup)});
  }
};

// Output helpers shared by commands: stdout or a file written atomically.
void emit(const std::string& text, const std::string& out_path = "");

}  // namespace foldhand::cli
