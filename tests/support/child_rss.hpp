#pragma once
// Memory bounds measured in a fresh process: `f` runs in a forked child, which reports what `f`
// returned and how much its peak RSS (the kernel's count, getrusage) grew over the call, so a
// test binary's own history of allocations cannot hide or fake the growth.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <functional>

namespace foldhand::testing {

struct ChildMeasurement {
  bool ok = false;  // the child reported back and exited 0
  double value = 0;
  double rss_growth_mb = 0;
};

inline ChildMeasurement measure_in_child(const std::function<double()>& f) {
  ChildMeasurement m;
  int pipefd[2];
  if (pipe(pipefd) != 0) return m;
  const pid_t pid = fork();
  if (pid == 0) {
    close(pipefd[0]);
    rusage before{};
    getrusage(RUSAGE_SELF, &before);
    const double v = f();
    rusage after{};
    getrusage(RUSAGE_SELF, &after);
    const double out[2] = {v, static_cast<double>(after.ru_maxrss - before.ru_maxrss) / 1024.0};
    [[maybe_unused]] const ssize_t n = write(pipefd[1], out, sizeof out);
    _exit(0);
  }
  close(pipefd[1]);
  double got[2] = {0, 0};
  const bool read_all = pid > 0 && read(pipefd[0], got, sizeof got) == sizeof got;
  close(pipefd[0]);
  int st = -1;
  if (pid > 0) waitpid(pid, &st, 0);
  m.ok = read_all && WIFEXITED(st) && WEXITSTATUS(st) == 0;
  m.value = got[0];
  m.rss_growth_mb = got[1];
  return m;
}

}  // namespace foldhand::testing
