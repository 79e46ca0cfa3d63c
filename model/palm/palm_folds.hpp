#pragma once
// Whether a hand's palm folds at all. A fixed palm (issue 14: only the fixed middle frame, no
// springs, no tendons, no palm servo) is a valid hand; it has no fold table, no palm pulses and no
// palm actuator. Every palm code path asks here first instead of finding out from a failed solve.
#include <string>

#include "model/hand/hand.hpp"

namespace foldhand::model::inline palm {

// Why the palm of `hand` does not fold, or "" when it does (a palm servo, at least one moving
// frame and at least one palm tendon).
inline std::string palm_fold_refusal(const Hand& hand) {
  const Palm& p = hand.palm;
  if (p.servo.empty()) return "the palm of this hand does not fold (no palm servo)";
  bool moving = false;
  for (const PalmFrame& f : p.frames) moving = moving || f.side != 0;
  if (!moving) return "the palm of this hand does not fold (no moving palm frame)";
  if (p.tendons.empty()) return "the palm of this hand does not fold (no palm tendon)";
  return "";
}

inline bool palm_folds(const Hand& hand) {
  return palm_fold_refusal(hand).empty();
}

}  // namespace foldhand::model::inline palm
