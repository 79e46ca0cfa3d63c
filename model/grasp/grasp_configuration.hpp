#pragma once
// A grasp configuration Ω ⊆ S (Sec. III.A) on any hand: which of the hand's fingers take part and
// whether the palm folds. Fingers are named by the hand's own names ("thumb,index,middle") or by
// their 1-based position in the hand file's finger list ("1,2,3", the paper's numbering on the
// paper's hand). The paper requires Ω to include the thumb; a hand without a finger named "thumb"
// has no such rule.
#include <string>
#include <vector>

#include "model/hand/hand.hpp"

namespace foldhand::model::grasp {

enum class PalmMode { kAdducted, kFolding };     // the paper's U and F
PalmMode parse_palm_mode(const std::string& s);  // "adducted" | "U" | "folding" | "F"
const char* palm_mode_name(PalmMode m);

struct GraspConfiguration {
  std::vector<int> fingers;  // 0-based indices into Hand::fingers, ascending
  PalmMode palm = PalmMode::kAdducted;
};

// The finger named "thumb", or −1: the paper's Ω must contain it (Sec. III.A).
int thumb_index(const Hand& hand);

// Parses a comma-separated list of finger names or 1-based numbers (mixed is fine), checks it
// against the hand and returns ascending 0-based indices. Errors are InputError under `key`.
std::vector<int> parse_finger_list(const std::string& text, const Hand& hand,
                                   const std::string& key = "config");

// "thumb,index,middle": the configuration in the hand's own finger names.
std::string finger_names(const std::vector<int>& fingers, const Hand& hand);

// Why the configuration cannot be analysed on this hand ("" when it can): a palm mode the hand
// lacks (F on a fixed palm).
std::string configuration_not_applicable(const GraspConfiguration& config, const Hand& hand);

}  // namespace foldhand::model::grasp
