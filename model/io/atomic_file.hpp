#pragma once
// Output files are written to a temporary beside the target and renamed into place, so a failure
// or an interrupted run never leaves a half-written file.
#include <string>
#include <string_view>

#include "model/io/namespace_alias.hpp"

namespace foldhand::model::io {

// Writes `content` to `path` atomically (same-directory temporary + rename). Throws
// std::runtime_error naming the path on failure.
void write_file_atomic(const std::string& path, std::string_view content);

// Removes, under `dir` (recursively; nothing when it does not exist), the staging temporaries a
// killed write_file_atomic left behind: hidden files named `.<name>.tmpXXXXXX`. Only for a
// folder no live writer uses (the caller holds its OutputLock). Returns how many it removed.
int remove_staging_leftovers(const std::string& dir);

// True for a name write_file_atomic stages under: `.<name>.tmp` and six more characters.
bool is_staging_name(const std::string& filename);

// Reads a whole file; throws InputError naming the path when it cannot be read.
std::string read_file(const std::string& path);

// Creates a directory and its parents; throws naming the path on failure.
void make_directories(const std::string& path);

}  // namespace foldhand::model::io
