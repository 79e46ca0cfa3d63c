// foldhand: design optimisation, geometry/spring tuning and sensor calibration for tendon-driven
// hands with a folding palm. Each subcommand lives in its own file under cli/.
//
// Two executables are built from this file (CMakeLists.txt). `foldhand-full` registers every
// command. `foldhand`, the one users run, registers only the commands that need neither MuJoCo
// nor Ceres' solver nor NLopt (FOLDHAND_LIGHT_COMMANDS: the workspace, grasp analysis, palm,
// hand and firmware commands) and loads Ipopt only when it solves a program
// (model/solvers/jet_nlp.cpp), so it loads 9 shared libraries instead of 42 and starts in ≈ 6 ms
// instead of ≈ 16 ms (issue 18: start-up was a tenth of a 2^18-sample workspace run);
// for any other first word — another command, none, --help (--version it answers) — it executes
// `foldhand-full` from its own directory with the same arguments, which then behaves exactly as
// before (≈ 3 ms later).
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>

#include "cli/command.hpp"
#include "cli/command_tree.hpp"
#include "cli/heap_setup.hpp"
#include "model/io/atomic_file.hpp"
#include "model/io/input_error.hpp"
#include "model/io/utf8.hpp"
#include "model/io/version.hpp"
#include "model/util/executable_dir.hpp"

namespace foldhand::cli {

std::vector<CommandSpec>& registry() {
  static std::vector<CommandSpec> r;
  return r;
}

void emit(const std::string& text, const std::string& out_path) {
  if (out_path.empty() || out_path == "-") {
    std::fwrite(text.data(), 1, text.size(), stdout);
    std::fflush(stdout);
  } else {
    io::write_file_atomic(out_path, text);
  }
}

}  // namespace foldhand::cli

namespace {

int run(int argc, char** argv);

#ifdef FOLDHAND_FULL_CLI
// True when argv[1] is a command this executable registers, or --version (the same answer).
bool registered_here(int argc, char** argv) {
  if (argc < 2) return false;
  const std::string word = argv[1];
  if (word == "--version") return true;
  for (const foldhand::cli::CommandSpec& c : foldhand::cli::registry())
    if (c.path == word) return true;
  return false;
}

// Replaces this process with the full CLI beside this executable; returns only on failure.
int run_full(char** argv) {
  const std::string dir = foldhand::model::executable_dir();
  const std::string full = dir + "/" + FOLDHAND_FULL_CLI;
  execv(full.c_str(), argv);
  std::cerr << "foldhand: error: cannot run " << full << " (" << std::strerror(errno)
            << "): it is built beside foldhand (cmake --build build)\n";
  return 1;
}
#endif

}  // namespace

int main(int argc, char** argv) {
#ifdef FOLDHAND_FULL_CLI
  if (!registered_here(argc, argv)) return run_full(argv);
#endif
  return run(argc, argv);
}

namespace {

int run(int argc, char** argv) {
  using namespace foldhand;
  cli::configure_heap();  // page faults: cli/heap_setup.hpp
  CLI::App app{
      "foldhand: design studies, spring/geometry tuning and sensor calibration for "
      "tendon-driven hands with a folding palm"};
  app.set_version_flag("--version", std::string("foldhand ") + kVersion);
  app.require_subcommand(1);
  // The tree from the registered paths, parents first; a registration that cannot be built is a
  // bug of this program, reported before any argument is looked at.
  try {
    cli::build_command_tree(app, cli::registry());
  } catch (const std::logic_error& e) {
    std::cerr << "foldhand: internal error: " << e.what() << "\n";
    return 1;
  }
  // One error path: every refusal of input — a file, a spec, a log, or the command line itself —
  // prints `foldhand: error: …` and exits 2. Only --help and --version (CLI11's Success
  // exceptions) print through CLI11 and exit 0; anything else escaping is an internal error: 1.
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // CLI11's own codes (105 missing option, 106 bad value, 109 extra arguments, …) become 2;
    // its message names the option, and the hint names the (sub)command whose --help to read.
    std::string cmd = "foldhand";
    for (const CLI::App* a = &app; a;) {
      const auto subs = a->get_subcommands();
      a = subs.empty() ? nullptr : subs.front();
      if (a) cmd += " " + a->get_name();
    }
    std::string what = e.what();
    // CLI11 reports a mistyped command as "A subcommand is required"; name the word instead.
    if (cmd == "foldhand" && argc > 1 && argv[1][0] != '-') {
      std::string names;
      for (const CLI::App* s : app.get_subcommands({}))
        names += (names.empty() ? "" : ", ") + s->get_name();
      what = "unknown command '" + std::string(argv[1]) + "' (commands: " + names + ")";
    }
    std::cerr << "foldhand: error: " << io::utf8_escape_invalid(what) << " (see '" << cmd
              << " --help')\n";
    return 2;
  } catch (const InputError& e) {
    // Parsers may echo outside text; what reaches the terminal is always well-formed UTF-8.
    std::cerr << "foldhand: error: " << io::utf8_escape_invalid(e.what()) << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "foldhand: error: " << io::utf8_escape_invalid(e.what()) << "\n";
    return 1;
  } catch (...) {
    std::cerr << "foldhand: error: unknown internal error\n";
    return 1;
  }
  return 0;
}

}  // namespace
