#include "model/grasp/contact_csv.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <string_view>
#include <vector>

#include "model/io/atomic_file.hpp"
#include "model/io/input_error.hpp"

namespace foldhand::model::grasp {
namespace {

constexpr std::array<const char*, 6> kColumns = {"x_m", "y_m", "z_m", "nx", "ny", "nz"};

std::string_view trim(std::string_view s) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_commas(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(
        trim(line.substr(start, comma == std::string_view::npos ? line.npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

}  // namespace

ContactSet parse_contacts_csv(const std::string& text, const std::string& source_name) {
  ContactSet contacts;
  bool header_seen = false;
  int header_line = 0;
  int line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::string_view raw(text.data() + pos,
                               (nl == std::string::npos ? text.size() : nl) - pos);
    pos = nl == std::string::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    const std::string_view line = trim(raw);
    if (line.empty() || line.front() == '#') continue;
    const std::vector<std::string_view> fields = split_commas(line);
    if (!header_seen) {
      bool ok = fields.size() == kColumns.size();
      for (std::size_t i = 0; ok && i < fields.size(); ++i) ok = fields[i] == kColumns[i];
      if (!ok)
        throw InputError(source_name, line_no, "header",
                         "expected the header '" + std::string(kContactCsvHeader) + "', got '" +
                             std::string(line) + "'");
      header_seen = true;
      header_line = line_no;
      continue;
    }
    if (fields.size() != kColumns.size())
      throw InputError(source_name, line_no, "",
                       "expected " + std::to_string(kColumns.size()) + " comma-separated values (" +
                           kContactCsvHeader + "), got " + std::to_string(fields.size()));
    std::array<double, 6> v{};
    for (std::size_t i = 0; i < fields.size(); ++i) {
      std::string_view f = fields[i];
      if (f.size() > 1 && f.front() == '+') f.remove_prefix(1);  // from_chars refuses a '+' sign
      const char* end = f.data() + f.size();
      auto [ptr, ec] = std::from_chars(f.data(), end, v[i]);
      if (f.empty() || ec != std::errc() || ptr != end || !std::isfinite(v[i]))
        throw InputError(source_name, line_no, kColumns[i],
                         "column " + std::to_string(i + 1) + ": expected a finite number, got '" +
                             std::string(fields[i]) + "'");
    }
    Contact c;
    c.position_m = Eigen::Vector3d(v[0], v[1], v[2]);
    const Eigen::Vector3d n(v[3], v[4], v[5]);
    const double norm = n.norm();
    if (!(norm > 1e-12) || !std::isfinite(norm))
      throw InputError(source_name, line_no, "nx,ny,nz",
                       "columns 4-6: expected a non-zero normal (pointing into the object)");
    c.normal = n / norm;
    contacts.push_back(c);
  }
  if (!header_seen)
    throw InputError(source_name, line_no, "header",
                     "expected the header '" + std::string(kContactCsvHeader) +
                         "' and at least one contact, got no data");
  if (contacts.empty())
    throw InputError(source_name, header_line, "",
                     "expected at least one contact row after the header");
  return contacts;
}

ContactSet load_contacts_csv(const std::string& path) {
  return parse_contacts_csv(io::read_file(path), path);
}

}  // namespace foldhand::model::grasp
