#pragma once
// Whether the in-hand rotation of Sec. III.C applies to a hand: it needs Ω = {1, 2, 3} with the
// thumb as finger 1 (force-controlled through its fingertip sensor), index and middle beside it
// (position-controlled), and a palm that folds (the rotation is driven by the fold).
#include <string>

#include "model/hand/hand.hpp"

namespace foldhand::model::inhand {

// "" when the simulation can run on this hand; otherwise why not, in a sentence without the
// final full stop (the report and the CLI both print it).
std::string inhand_not_applicable(const Hand& hand);

}  // namespace foldhand::model::inhand
