#pragma once
// Builds the subcommand tree from the registry (cli/command.hpp): parents before children by
// path, siblings in help order. A registration that cannot be built — a child whose parent path
// nobody registers, a path registered twice, a setup that adds a subcommand of another name — is
// a programming error: std::logic_error naming the path, raised at start-up before any argument
// is parsed (main() prints it and exits 1), so it cannot hide in a command nobody ran.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/command.hpp"

namespace foldhand::cli {

inline std::vector<std::string> command_words(const std::string& path) {
  std::istringstream in(path);
  std::vector<std::string> w;
  for (std::string x; in >> x;) w.push_back(x);
  return w;
}

// The direct subcommand of `app` named `name`, or nullptr (CLI11 2.1's get_subcommand throws).
inline CLI::App* find_subcommand(CLI::App& app, const std::string& name) {
  for (CLI::App* s : app.get_subcommands([](CLI::App*) { return true; }))
    if (s->get_name() == name) return s;
  return nullptr;
}

inline void build_command_tree(CLI::App& root, std::vector<CommandSpec> specs) {
  std::set<std::string> seen;
  for (const auto& s : specs) {
    const auto w = command_words(s.path);
    std::string canonical;
    for (const auto& x : w) canonical += (canonical.empty() ? "" : " ") + x;
    if (w.empty() || canonical != s.path)
      throw std::logic_error("subcommand path '" + s.path +
                             "': expected words separated by single spaces");
    if (!seen.insert(s.path).second)
      throw std::logic_error("subcommand '" + s.path + "' is registered twice");
  }
  // Shallower paths first: every parent exists before its children are set up. Within a depth
  // the help order, then the path, so the result is independent of the registry's order.
  std::sort(specs.begin(), specs.end(), [](const CommandSpec& a, const CommandSpec& b) {
    const size_t da = command_words(a.path).size(), db = command_words(b.path).size();
    if (da != db) return da < db;
    if (a.help_order != b.help_order) return a.help_order < b.help_order;
    return a.path < b.path;
  });
  for (const auto& s : specs) {
    const auto w = command_words(s.path);
    CLI::App* parent = &root;
    std::string parent_path;
    for (size_t i = 0; i + 1 < w.size(); ++i) {
      parent_path += (i ? " " : "") + w[i];
      parent = find_subcommand(*parent, w[i]);
      if (!parent)
        throw std::logic_error("subcommand '" + s.path + "' is registered under '" + parent_path +
                               "', which is not a command");
    }
    try {
      s.setup(*parent);
    } catch (const CLI::Error& e) {
      throw std::logic_error("subcommand '" + s.path + "': " + e.what());
    }
    if (!find_subcommand(*parent, w.back()))
      throw std::logic_error("subcommand '" + s.path + "': its setup added no subcommand '" +
                             w.back() + "'");
  }
}

}  // namespace foldhand::cli
