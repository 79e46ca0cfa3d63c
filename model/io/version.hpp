#pragma once
// The tool version recorded in every output (set by CMake from the project version).
#ifndef FOLDHAND_VERSION
#define FOLDHAND_VERSION "0.0.0-unknown"
#endif

namespace foldhand::model::io {
inline constexpr const char* kVersion = FOLDHAND_VERSION;
}  // namespace foldhand::model::io

// The stages above the model name this foldhand::io, and the version foldhand::kVersion.
namespace foldhand {
namespace io = model::io;
using model::io::kVersion;
}  // namespace foldhand
