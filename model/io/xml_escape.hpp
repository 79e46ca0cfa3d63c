#pragma once
// Text for XML and HTML: & < > " replaced by their entities (element text and quoted attributes
// alike). Used by the report's HTML and the URDF/MJCF exports.
#include <string>

#include "model/io/namespace_alias.hpp"

namespace foldhand::model::io {

inline std::string xml_escape(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

}  // namespace foldhand::model::io
