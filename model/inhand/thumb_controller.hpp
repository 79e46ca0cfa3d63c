#pragma once
// Item 4 of inhand_simulation.hpp: the thumb's force control (Fig. 7). The thumb's fingertip
// force goes through the sensor model (sensed_force_n) into the hand's incremental PD
// (model/control/thumb_pd.hpp); its command u is the thumb servo's winding angle, whose tendon
// excursion r_p·u either fixes the thumb's tendon length (underactuated thumb) or, on the free
// closing path (InHandOptions::thumb_on_free_path), its whole posture.
#include <array>

#include "model/control/thumb_pd.hpp"
#include "model/hand/hand.hpp"
#include "model/inhand/finger_model.hpp"
#include "model/inhand/inhand_simulation.hpp"
#include "model/inhand/state_view.hpp"

namespace foldhand::model::inhand {

class ThumbController {
 public:
  double u = 0, u_min = 0, u_max = 0;  // command and its range (rad of servo winding)
  bool touching = false;               // any force yet (before the first closing step none)

  // At a grasp candidate whose thumb flexion is `theta`: the command that pulls in its
  // excursion, the range its joints and servo travel allow, the loop reset. Returns the
  // excursion Σ r_j θ_j.
  double start(const Hand& hand, const FingerModel& thumb,
               const std::array<double, kMaxPhalanges>& theta);
  // One period of the PD loop: the command change for the thumb's present normal force.
  double increment(const Hand& hand, const FingerModel& thumb, double normal_force_n,
                   const InHandOptions& opt);
  // The present command into the instant: the thumb's tendon excursion and, on the free path,
  // its posture and tension (bisection on T: Σ r_j θ_j(T) rises with T).
  void apply(const FingerModel& thumb, Instant& s, StateView<double> x) const;

 private:
  control::ThumbPdState<double> pd_;  // e_{k−1}
};

}  // namespace foldhand::model::inhand
