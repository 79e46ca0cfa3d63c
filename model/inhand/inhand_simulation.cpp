// Quasi-static in-hand rotation (Sec. III.C, Eq. 10–12): the public entry points. The model is
// described in the header and in model/inhand/README.md; its parts are listed in
// inhand_driver.hpp.
#include "model/inhand/inhand_simulation.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "model/inhand/inhand_driver.hpp"
#include "model/io/text_format.hpp"
#include "model/util/parallel_for.hpp"

namespace foldhand::model::inhand {

std::string GraspSearchCounts::summary() const {
  return std::to_string(placements) + " candidate placements, " + std::to_string(touching) +
         " touch the sphere with all three pads, " + std::to_string(clear_palm) +
         " clear the palm, " + std::to_string(on_pads) + " touch within " +
         std::to_string(static_cast<int>(pad_half_angle_deg)) + " deg of the pad normals" +
         (on_pads == 0 && nearest_pad_angle_deg >= 0
              ? " (the nearest has the " + nearest_pad_finger + "'s contact " +
                    io::fmt("%.1f", nearest_pad_angle_deg) + " deg off its pad normal)"
              : std::string()) +
         ", " + std::to_string(servo_margin) + " leave the thumb servo its margin, " +
         std::to_string(balanced) + " are balanced within the friction cones (mu " +
         std::to_string(friction_mu).substr(0, 4) + ")";
}

std::string NoGrasp::message() const {
  const std::string head = "no tripod fingertip grasp of a " +
                           std::to_string(diameter_m * 1e3).substr(0, 5) +
                           " mm sphere with the palm adducted: " + search.summary();
  if (tried == 0) return head;
  std::string reasons;
  for (const std::string& l : losses) reasons += (reasons.empty() ? "" : "; ") + l;
  return head + "; the " + std::to_string(tried) +
         " nearest mid-range tried lost the object while closing or lifting (" + reasons + ")";
}

InHandOutcome run_inhand(const Hand& hand, const InHandObject& object,
                         const InHandOptions& options) {
  if (!(object.diameter_m > 0)) throw std::invalid_argument("object diameter must be > 0");
  if (!(object.mass_kg > 0)) throw std::invalid_argument("object mass must be > 0");
  if (options.steps < 1) throw std::invalid_argument("steps must be >= 1");
  if (!(options.palm_travel_fraction >= 0 && options.palm_travel_fraction <= 1))
    throw std::invalid_argument("palm travel fraction must lie in [0, 1]");
  if (options.substeps < 1 || options.pd_periods < 0 || options.grasp_periods < 1)
    throw std::invalid_argument("substeps and grasp periods must be >= 1, PD periods >= 0");
  if (hand.fingers.size() < static_cast<size_t>(kF))
    throw std::invalid_argument("in-hand rotation needs thumb, index and middle (3 fingers)");
  if (!(options.grasp_preload_m >= 0 && options.grasp_preload_m < 0.5 * object.diameter_m))
    throw std::invalid_argument("grasp preload must lie in [0, object radius)");
  if (!(options.gravity_direction.norm() > 0))
    throw std::invalid_argument("gravity direction must be non-zero");
  Simulator sim(hand, object, options);
  return sim.run();
}

InHandResult simulate_inhand(const Hand& hand, const InHandObject& object,
                             const InHandOptions& options) {
  InHandOutcome out = run_inhand(hand, object, options);
  if (!out.grasped()) throw std::invalid_argument(out.no_grasp.message());
  return std::move(*out.result);
}

std::vector<Table3Object> table3_objects() {
  // Table III: bell pepper, apple, sphere (Sec. IV.B).
  return {{"bell pepper", {0.065, 0.011}, 25.1, 5.66},
          {"apple", {0.075, 0.024}, 18.8, 12.4},
          {"sphere", {0.100, 0.100}, 13.0, 15.2}};
}

std::vector<InHandTableRow> inhand_table3(const Hand& hand, const InHandOptions& options,
                                          int threads) {
  const std::vector<Table3Object> objects = table3_objects();
  std::vector<InHandTableRow> out(objects.size());
  // One object per task: the runs share nothing but the hand (read only), and each writes its
  // own row, so the rows do not depend on the thread count.
  util::parallel_for(static_cast<int>(objects.size()), util::resolve_threads(threads), [&](int i) {
    const Table3Object& t = objects[static_cast<size_t>(i)];
    InHandTableRow& row = out[static_cast<size_t>(i)];
    row.name = t.name;
    row.object = t.object;
    row.paper_rotation_rad = t.paper_rotation_deg * kDeg;
    row.paper_translation_m = t.paper_translation_mm * 1e-3;
    try {
      const InHandOutcome o = run_inhand(hand, t.object, options);
      if (!o.grasped()) {
        row.note = o.no_grasp.message();
        return;
      }
      const InHandResult& r = *o.result;
      row.simulated = !r.steps.empty();
      row.completed = r.completed;
      row.rotation_rad = r.rotation_rad;
      row.translation_m = r.translation_norm_m;
      row.max_residual_n = r.max_residual_n;
      row.steps = r.steps;
      row.path = r.path;
      row.lost_past_palm_fraction = r.lost_past_palm_fraction;
      if (!r.completed && !r.steps.empty()) {
        // Say how far the palm got: the figures are those of the last step held; the grasp was
        // last in equilibrium a little further (between steps).
        char buf[128];
        std::snprintf(buf, sizeof buf,
                      "grasp held to palm fraction %.2f (the figures), lost past %.3f: ",
                      r.steps.back().palm_fraction, r.lost_past_palm_fraction);
        row.note = buf + r.lost_reason;
      } else {
        row.note = r.lost_reason;
      }
    } catch (const std::exception& e) {  // options the model refuses (invalid_argument)
      row.note = e.what();
    }
  });
  return out;
}

}  // namespace foldhand::model::inhand
