#pragma once
// The static inline C helpers of hand_params.h: firmware_params/runtime/hand_params_runtime.h,
// embedded into the library when it is built (runtime/embed_runtime.cmake), cut into the sections
// the emitter copies into the header.
#include <string>
#include <string_view>
#include <vector>

namespace foldhand::firmware {

// The checked-in file, byte for byte.
std::string_view runtime_file_text();

// The names of the file's sections, in file order.
std::vector<std::string> runtime_section_names();

// The text of one section (from the line after its marker to the line before the next one).
// Throws std::logic_error for a name the file does not have: a build whose runtime file lost a
// section must not emit a header without it.
std::string_view runtime_section(std::string_view name);

}  // namespace foldhand::firmware
