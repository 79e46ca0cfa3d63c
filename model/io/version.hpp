#pragma once
// The tool version recorded in every output (set by CMake from the project version).
#ifndef FOLDHAND_VERSION
#define FOLDHAND_VERSION "0.0.0-unknown"
#endif

namespace foldhand {
inline constexpr const char* kVersion = FOLDHAND_VERSION;
}
