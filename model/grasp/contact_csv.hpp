#pragma once
// Contact sets from CSV, for contacts a user measured or planned (`foldhand quality`).
//
// Format: an optional run of comment lines (starting with '#') and blank lines, then the header
//     x_m,y_m,z_m,nx,ny,nz
// then one contact per line: position in metres, normal pointing INTO the object (any length; it
// is normalised here). Spaces around fields and CRLF line ends are accepted; comment and blank
// lines may appear anywhere. Every error is a foldhand::InputError naming the file, the line and
// the column, and saying what was expected.
#include <string>

#include "model/grasp/contact.hpp"

namespace foldhand::model::grasp {

inline constexpr const char* kContactCsvHeader = "x_m,y_m,z_m,nx,ny,nz";

// Parses CSV text; `source_name` is used in error messages. Throws InputError for a missing or
// wrong header, a wrong field count, a non-numeric or non-finite value, a zero normal, or no rows.
ContactSet parse_contacts_csv(const std::string& text, const std::string& source_name);

// Reads and parses a file; errors name `path`.
ContactSet load_contacts_csv(const std::string& path);

}  // namespace foldhand::model::grasp
