#pragma once
// SHA-256 (FIPS 180-4) for provenance: hand-file hashes, input-log hashes, firmware source hash.
#include <string>
#include <string_view>

namespace foldhand::model::io {

// Lower-case hex digest of `data`.
std::string sha256_hex(std::string_view data);

}  // namespace foldhand::model::io

// The stages above the model name these foldhand::io (and use them as io::…).
namespace foldhand {
namespace io = model::io;
}  // namespace foldhand
