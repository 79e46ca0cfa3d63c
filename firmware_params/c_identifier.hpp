#pragma once
// Names from input files (sensors, servos, fingers, palm frames) become C identifiers and comment
// text in the generated header. Both mappings are deterministic and total, so that no name (one
// holding `*/`, quotes, backslashes, trigraphs or a newline) can break the header.
#include <string>

namespace foldhand::firmware {

// Upper-case C identifier fragment: ASCII letters upper-cased, digits kept, every other byte
// (punctuation, spaces, UTF-8 bytes) becomes '_', runs of '_' collapse to one, leading and
// trailing '_' are dropped. Returns "" when nothing is left (the caller reports the input error).
// The fragment is always used after a "HAND_<KIND>_" prefix, so a leading digit is harmless.
std::string c_identifier(const std::string& name);

// c_identifier without a leading or trailing `kind` word (upper case, e.g. "SERVO"), which the
// HAND_<KIND>_ prefix already says: "thumb_servo" → "THUMB", "servo_palm" → "PALM"; a name that is
// only the word keeps it ("servo" → "SERVO").
std::string c_identifier_without_kind(const std::string& name, const std::string& kind);

// Text safe inside a C block comment and a C string literal: printable ASCII other than
// `*`, `\`, `"`, `'` and `?` is kept (so no `*/`, `/*`, line splice or trigraph can form); every
// other byte becomes '_'. Newlines and tabs become spaces.
std::string comment_safe(const std::string& text);

}  // namespace foldhand::firmware
