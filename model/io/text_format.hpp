#pragma once
// The one printf-style formatter for report text, tables and labels. printf formats are kept (not
// std::format) because the outputs are compared byte for byte and were written with them; the
// compiler checks each format against its arguments. Shortest round-trip text is number_text.hpp.
#include <cstdarg>
#include <cstdio>
#include <string>

#include "model/io/namespace_alias.hpp"

namespace foldhand::model::io {

inline std::string vfmt(const char* format, std::va_list ap) {
  std::va_list again;
  va_copy(again, ap);
  char small[256];
  const int n = std::vsnprintf(small, sizeof small, format, ap);
  std::string out;
  if (n < 0) {
    out = "";
  } else if (static_cast<std::size_t>(n) < sizeof small) {
    out.assign(small, static_cast<std::size_t>(n));
  } else {
    out.resize(static_cast<std::size_t>(n));
    std::vsnprintf(out.data(), out.size() + 1, format, again);
  }
  va_end(again);
  return out;
}

inline std::string fmt(const char* format, ...) __attribute__((format(printf, 1, 2)));
inline std::string fmt(const char* format, ...) {
  std::va_list ap;
  va_start(ap, format);
  std::string out = vfmt(format, ap);
  va_end(ap);
  return out;
}

}  // namespace foldhand::model::io
