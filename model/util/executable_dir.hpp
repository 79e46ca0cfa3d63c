#pragma once
// The folder of the running executable (Linux: /proc/self/exe), "." when it cannot be read: where
// the CLI finds foldhand-full and the solvers their Ipopt module.
#include <unistd.h>

#include <string>

namespace foldhand::model::inline util {

inline std::string executable_dir() {
  std::string self(4096, '\0');
  const ssize_t n = readlink("/proc/self/exe", self.data(), self.size() - 1);
  if (n <= 0) return ".";
  self.resize(static_cast<size_t>(n));
  const size_t slash = self.rfind('/');
  return slash == std::string::npos ? "." : self.substr(0, slash);
}

}  // namespace foldhand::model::inline util
