#pragma once
// ASCII case folding and whitespace trimming for names in input files (log column headers,
// sensor ids): locale-independent, so a header reads the same on every machine.
#include <string>
#include <string_view>

#include "model/io/namespace_alias.hpp"

namespace foldhand::model::io {

inline bool ascii_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

inline std::string ascii_lower(std::string s) {
  for (char& c : s)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return s;
}

inline std::string_view ascii_trim_view(std::string_view s) {
  while (!s.empty() && ascii_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && ascii_space(s.back())) s.remove_suffix(1);
  return s;
}

inline std::string ascii_trim(const std::string& s) {
  return std::string(ascii_trim_view(s));
}

}  // namespace foldhand::model::io
