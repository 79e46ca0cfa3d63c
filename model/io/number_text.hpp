#pragma once
// Shortest decimal text that reads back as the same double (std::to_chars): for files compared
// byte for byte (sweep CSVs), hand-file edits and labels that must tell 65 from 65.5.
#include <charconv>
#include <string>

#include "model/io/namespace_alias.hpp"

namespace foldhand::model::io {

inline std::string number_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace foldhand::model::io
