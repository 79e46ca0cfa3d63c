#pragma once
// Running the built `foldhand` (FOLDHAND_CLI, defined for every test executable) from a test, and
// reading a file whole: shared by the CLI tests of every area.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace foldhand::testing {

struct CliResult {
  int status = -1;  // the exit status, −1 when the command did not exit normally
  std::string out;  // stdout, and stderr too when merged
};

inline CliResult run_cli(const std::string& args, bool merge_stderr = true) {
  const std::string cmd =
      std::string("'") + FOLDHAND_CLI + "' " + args + (merge_stderr ? " 2>&1" : " 2>/dev/null");
  CliResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// Starts the CLI with `args` (no shell) in folder `cwd` when given, stdout to `out` and stderr to
// `err` (discarded by default), and returns at once: for the tests that signal or kill a run.
inline pid_t spawn_cli(const std::vector<std::string>& args, const std::filesystem::path& cwd = {},
                       const std::filesystem::path& out = "/dev/null",
                       const std::filesystem::path& err = "/dev/null") {
  const pid_t pid = fork();
  if (pid == 0) {
    if (!cwd.empty() && chdir(cwd.c_str()) != 0) _exit(126);
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(o, 1);
    dup2(e, 2);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(FOLDHAND_CLI));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(FOLDHAND_CLI, argv.data());
    _exit(127);
  }
  return pid;
}

// A fresh, empty folder of the system's temporary directory, unique to this test process.
inline std::filesystem::path scratch_dir(const std::string& tag) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / ("foldhand_" + tag + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace foldhand::testing
