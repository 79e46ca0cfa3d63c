#pragma once
// SHA-256 (FIPS 180-4) for provenance: hand-file hashes, input-log hashes, firmware source hash.
#include <string>
#include <string_view>

#include "model/io/namespace_alias.hpp"

namespace foldhand::model::io {

// Lower-case hex digest of `data`.
std::string sha256_hex(std::string_view data);

}  // namespace foldhand::model::io
