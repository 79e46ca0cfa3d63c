#pragma once
#include "model/hand/hand.hpp"

namespace foldhand::model::inline hand {

// The paper's Folding Hand: published values exactly, unpublished ones as documented estimates
// that fit the 203 × 72 × 45 mm envelope (see default_hand.cpp and the README's model section).
Hand default_hand();

}  // namespace foldhand::model::inline hand
