#pragma once
// validate_hand: the consistency checks of a Hand, whether read from a file (hand_yaml.hpp) or
// built in code or edited by path (hand_parameter.hpp). Core library: no YAML here, only the
// schema's bounds and the relations between keys (hand_validate.cpp).
#include <string>

#include "model/hand/hand.hpp"

namespace foldhand::model::inline hand {

// Consistency checks (positive dimensions, ordered limits, existing references, servo timing,
// palm topology...). Throws InputError naming `source_name` and the dotted key of the offending
// value (line 0: a Hand built in code has no line).
void validate_hand(const Hand& hand, const std::string& source_name);

}  // namespace foldhand::model::inline hand
