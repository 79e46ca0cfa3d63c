#pragma once
// Shared by the hand file's reader, validator and writer (model/hand/hand_{read,validate,write}
// .cpp); not part of the public API (hand_yaml.hpp).
#include <map>
#include <string>

#include "model/hand/hand.hpp"

namespace foldhand::model::inline hand::detail {

// The YAML line of every dotted key the reader saw ("fingers[1].phalanges[0].length_mm" → 12).
using LineMap = std::map<std::string, int>;

// validate_hand with the reader's lines: an error on a key names its line, or the line of its
// nearest recorded ancestor (a defaulted key reports its mapping).
void validate_hand_lines(const Hand& hand, const std::string& source_name, const LineMap* lines);

}  // namespace foldhand::model::inline hand::detail
