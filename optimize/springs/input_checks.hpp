#pragma once
// Option checks shared by the torsion and extension spring calculators: a refused value names the
// command-line option it came from.
#include <cstdio>
#include <string>

#include "model/io/input_error.hpp"

namespace foldhand::optimize::springs::detail {

inline std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

inline void require(bool ok, const char* key, const std::string& msg) {
  if (!ok) throw InputError("command line", 0, key, msg);
}

}  // namespace foldhand::optimize::springs::detail
