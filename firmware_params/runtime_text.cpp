// Cuts the embedded runtime file into its sections. Markers are whole lines
// "/* @section NAME: where it goes */" and a final "/* @end */".
#include "firmware_params/runtime_text.hpp"

#include <map>
#include <stdexcept>

namespace foldhand::firmware {

namespace {

constexpr char kRuntimeFile[] =
#include "firmware_params/hand_params_runtime.inc"
    ;

struct Sections {
  std::vector<std::string> names;
  std::map<std::string, std::string_view, std::less<>> text;
};

Sections cut(std::string_view file) {
  Sections s;
  constexpr std::string_view kOpen = "/* @section ", kEnd = "/* @end */";
  std::string current;
  size_t body = std::string_view::npos;
  for (size_t at = 0; at < file.size();) {
    size_t eol = file.find('\n', at);
    eol = eol == std::string_view::npos ? file.size() : eol + 1;
    const std::string_view line = file.substr(at, eol - at);
    const bool open = line.substr(0, kOpen.size()) == kOpen;
    if (open || line.substr(0, kEnd.size()) == kEnd) {
      if (body != std::string_view::npos) s.text[current] = file.substr(body, at - body);
      if (!open) return s;
      const size_t colon = line.find(':');
      current = std::string(line.substr(kOpen.size(), colon - kOpen.size()));
      if (s.text.count(current)) throw std::logic_error("runtime section '" + current + "' twice");
      s.names.push_back(current);
      body = eol;
    }
    at = eol;
  }
  throw std::logic_error("hand_params_runtime.h: no '/* @end */' marker");
}

const Sections& sections() {
  static const Sections s = cut(runtime_file_text());
  return s;
}

}  // namespace

std::string_view runtime_file_text() {
  return {kRuntimeFile, sizeof kRuntimeFile - 1};
}

std::vector<std::string> runtime_section_names() {
  return sections().names;
}

std::string_view runtime_section(std::string_view name) {
  const auto& t = sections().text;
  const auto it = t.find(name);
  if (it == t.end())
    throw std::logic_error("firmware_params/runtime/hand_params_runtime.h has no section '" +
                           std::string(name) + "'");
  return it->second;
}

}  // namespace foldhand::firmware
