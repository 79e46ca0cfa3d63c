#pragma once
// The in-hand simulation's driver (items 1 and 5 of inhand_simulation.hpp): the grasp search,
// stage G from each candidate until one holds, then the palm steps, each followed by the thumb's
// force loop; the record of every step. Its parts: grasp_search.hpp (item 1), contact_law.hpp
// (item 2), equilibrium_residual.hpp and equilibrium_path.hpp (item 3 and the path following of
// item 5), thumb_controller.hpp (item 4).
#include <string>
#include <vector>

#include "model/hand/hand.hpp"
#include "model/inhand/contact_law.hpp"
#include "model/inhand/equilibrium_path.hpp"
#include "model/inhand/finger_model.hpp"
#include "model/inhand/grasp_search.hpp"
#include "model/inhand/inhand_simulation.hpp"
#include "model/inhand/thumb_controller.hpp"
#include "model/palm/palm_table.hpp"

namespace foldhand::model::inhand {

class Simulator {
 public:
  Simulator(const Hand& hand, const InHandObject& obj, const InHandOptions& opt);
  InHandOutcome run();

 private:
  // Palm at table row `row` scaled by palm_travel_fraction: the frame angles are interpolated
  // linearly between the rows of the quasi-static fold table (exact at fractions 0 and 1).
  void set_palm_row(double row);
  void build_table();
  bool try_grasp(const GraspCandidate& c);  // stage G; false when the object is lost
  void start_candidate(const GraspCandidate& c);
  bool release_fingers();             // index and middle from held postures to underactuated
  bool move_palm_to(double row);      // continuation in the palm, solving on the way
  bool move_thumb_to(double target);  // continuation in the thumb command, solving on the way
  bool settle_thumb_force();          // the force loop's steady state (stage G)
  bool pd_period();                   // one period of the loop, then the new equilibrium
  double pd_increment() {
    return thumb_.increment(hand_, fingers_[0], path_.contacts[0].f_n, opt_);
  }
  void apply_thumb_command() { thumb_.apply(fingers_[0], path_.s, path_.state()); }
  InHandStep record(int step) const;
  double palm_fraction() const;  // palm servo angle / full travel, now

  const Hand& hand_;
  InHandObject obj_;
  InHandOptions opt_;
  Fingers fingers_;
  ContactParams P_;
  EquilibriumPath path_;  // the state and its solver (refers to fingers_, P_, opt_)
  ThumbController thumb_;
  // The palm: fold table built once a grasp exists (build_table), the adducted palm's frame
  // angles (its first row), the present fractional row and servo angle.
  PalmTable table_;
  std::vector<double> adducted_;
  double palm_row_ = 0;
  double palm_servo_ = 0;
  long grasp_budget_left_ = 0;  // for all of stage G's candidates together
  InHandResult result_;
};

}  // namespace foldhand::model::inhand
