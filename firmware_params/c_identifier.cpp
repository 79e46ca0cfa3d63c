#include "firmware_params/c_identifier.hpp"

namespace foldhand::firmware {

std::string c_identifier(const std::string& name) {
  std::string out;
  for (unsigned char c : name) {
    char m;
    if (c >= 'a' && c <= 'z')
      m = static_cast<char>(c - 'a' + 'A');
    else if ((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'))
      m = static_cast<char>(c);
    else
      m = '_';
    if (m == '_' && (out.empty() || out.back() == '_')) continue;
    out.push_back(m);
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out;
}

std::string c_identifier_without_kind(const std::string& name, const std::string& kind) {
  std::string id = c_identifier(name);
  if (kind.empty() || id == kind) return id;
  const std::string tail = "_" + kind, head = kind + "_";
  if (id.size() > tail.size() && id.compare(id.size() - tail.size(), tail.size(), tail) == 0)
    id.resize(id.size() - tail.size());
  else if (id.size() > head.size() && id.compare(0, head.size(), head) == 0)
    id.erase(0, head.size());
  return id;
}

std::string comment_safe(const std::string& text) {
  std::string out;
  for (unsigned char c : text) {
    if (c == '\n' || c == '\r' || c == '\t')
      out.push_back(' ');
    else if (c < 0x20 || c > 0x7e || c == '*' || c == '\\' || c == '"' || c == '\'' || c == '?')
      out.push_back('_');
    else
      out.push_back(static_cast<char>(c));
  }
  return out;
}

}  // namespace foldhand::firmware
