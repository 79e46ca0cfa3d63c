#pragma once
// Output files are written to a temporary beside the target and renamed into place, so a failure
// or an interrupted run never leaves a half-written file.
#include <string>
#include <string_view>

namespace foldhand::io {

// Writes `content` to `path` atomically (same-directory temporary + rename). Throws
// std::runtime_error naming the path on failure.
void write_file_atomic(const std::string& path, std::string_view content);

// Reads a whole file; throws InputError naming the path when it cannot be read.
std::string read_file(const std::string& path);

// Creates a directory and its parents; throws naming the path on failure.
void make_directories(const std::string& path);

}  // namespace foldhand::io
