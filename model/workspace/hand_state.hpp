#pragma once
// The three hand states of Fig. 3b–d, and which joints the Monte Carlo draws in each.
//  - kFixed:     palm adducted, compliant bases locked at 0; flexion joints over their ranges.
//  - kCompliant: palm adducted; compliant bases free within their range (treated as active, as
//                the paper does, Sec. III.A).
//  - kFolding:   palm over its whole travel (palm-servo angle → frame angles from the quasi-static
//                equilibrium, model/palm) and compliant bases free.
#include <string>

namespace foldhand::model::inline workspace {

enum class HandState { kFixed, kCompliant, kFolding };

HandState parse_hand_state(const std::string& name);  // throws std::invalid_argument
const char* hand_state_name(HandState s);

}  // namespace foldhand::model::inline workspace
