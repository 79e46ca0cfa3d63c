#include "model/inhand/inhand_applicability.hpp"

#include "model/grasp/grasp_configuration.hpp"
#include "model/inhand/inhand_simulation.hpp"
#include "model/kinematics/finger_chain.hpp"
#include "model/palm/palm_folds.hpp"

namespace foldhand::model::inhand {

std::string inhand_not_applicable(const Hand& hand) {
  if (hand.fingers.size() < static_cast<size_t>(kInHandFingers))
    return "the in-hand rotation uses three fingers (Ω = {1, 2, 3}: thumb, index, middle) and this "
           "hand has " +
           std::to_string(hand.fingers.size());
  if (hand.fingers[0].name != "thumb") {
    const int t = grasp::thumb_index(hand);
    return t < 0 ? std::string("the hand has no thumb (no finger named thumb) to force-control")
                 : "the in-hand rotation force-controls finger 1 as the thumb, and this hand's "
                   "thumb is finger " +
                       std::to_string(t + 1);
  }
  if (!model::palm_folds(hand))
    return "the rotation is driven by folding the palm, and the palm of this hand does not fold";
  for (int i = 0; i < kInHandFingers; ++i) {
    const Finger& f = hand.fingers[static_cast<size_t>(i)];
    if (f.phalanges.size() > static_cast<size_t>(kMaxPhalanges))
      return "finger '" + f.name + "' has " + std::to_string(f.phalanges.size()) +
             " phalanges; the model takes at most " + std::to_string(kMaxPhalanges);
  }
  if (hand.sensor_index(hand.fingers[0].sensor) < 0)
    return "the thumb has no fingertip sensor for its force control";
  return "";
}

}  // namespace foldhand::model::inhand
