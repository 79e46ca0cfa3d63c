#include "model/workspace/hand_state.hpp"

#include <stdexcept>

namespace foldhand::model::inline workspace {

HandState parse_hand_state(const std::string& name) {
  if (name == "fixed") return HandState::kFixed;
  if (name == "compliant") return HandState::kCompliant;
  if (name == "folding") return HandState::kFolding;
  throw std::invalid_argument("unknown hand state '" + name +
                              "' (expected fixed, compliant or folding)");
}

const char* hand_state_name(HandState s) {
  switch (s) {
    case HandState::kFixed:
      return "fixed";
    case HandState::kCompliant:
      return "compliant";
    case HandState::kFolding:
      return "folding";
  }
  return "?";
}

}  // namespace foldhand::model::inline workspace
