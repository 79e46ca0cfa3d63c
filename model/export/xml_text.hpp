#pragma once
// Text pieces shared by the URDF and MJCF writers: numbers in shortest round-trip form (no "-0"),
// 3-vectors, attribute text (io::xml_escape) and comment-safe text.
#include <Eigen/Core>
#include <string>

#include "model/io/number_text.hpp"
#include "model/io/xml_escape.hpp"

namespace foldhand::model::exporting {

inline std::string xml_number(double v) {
  return io::number_text(v == 0 ? 0.0 : v);
}

inline std::string xml_vector(const Eigen::Vector3d& v) {
  return xml_number(v.x()) + " " + xml_number(v.y()) + " " + xml_number(v.z());
}

inline std::string xml_attribute(const std::string& s) {
  return io::xml_escape(s);
}

// An XML comment may not contain "--".
inline std::string xml_comment(std::string s) {
  for (size_t at = s.find("--"); at != std::string::npos; at = s.find("--", at))
    s.replace(at, 2, "- -");
  return s;
}

}  // namespace foldhand::model::exporting
