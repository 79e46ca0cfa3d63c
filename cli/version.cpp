// `foldhand version`: prints the tool version (the same string every output records).
#include <iostream>

#include "cli/command.hpp"
#include "model/io/version.hpp"

namespace {
foldhand::cli::Command reg("version", 900, [](CLI::App& app) {
  auto* c = app.add_subcommand("version", "Print the tool version");
  c->callback([] { std::cout << "foldhand " << foldhand::kVersion << "\n"; });
});
}  // namespace
