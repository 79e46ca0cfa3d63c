#pragma once
// The tool version recorded in every output (set by CMake from the project version).
#include "model/io/namespace_alias.hpp"

#ifndef FOLDHAND_VERSION
#define FOLDHAND_VERSION "0.0.0-unknown"
#endif

namespace foldhand::model::io {
inline constexpr const char* kVersion = FOLDHAND_VERSION;
}  // namespace foldhand::model::io

// The stages above the model name the version foldhand::kVersion.
namespace foldhand {
using model::io::kVersion;
}  // namespace foldhand
