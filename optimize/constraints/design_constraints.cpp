// Design constraints (see design_constraints.hpp for the forms).
#include "optimize/constraints/design_constraints.hpp"

#include <algorithm>
#include <cmath>

#include "model/grasp/grasp_configuration.hpp"
#include "model/hand/hand_extent.hpp"
#include "model/hand/hand_parameter.hpp"
#include "model/palm/palm_equilibrium.hpp"
#include "model/palm/palm_folds.hpp"
#include "model/palm/palm_geometry.hpp"
#include "optimize/springs/torsion.hpp"

namespace foldhand::optimize {
namespace {

// σ/allowable − 1 for a torsion spring by geometry wound `deflection` from its free position.
ConstraintValue stress(const std::string& name, const model::TorsionSpringGeometry& g,
                       double deflection) {
  const auto a = springs::analyse_torsion(springs::from_geometry(g), std::fabs(deflection));
  return {name, a.stress_pa / a.allowable_pa - 1, a.stress_pa, a.allowable_pa, "Pa"};
}

}  // namespace

std::vector<ConstraintValue> palm_constraints(const model::Hand& hand, const ConstraintSpec& spec) {
  std::vector<ConstraintValue> out;
  // A fixed palm has no servo, tendon or release to constrain.
  if (!model::palm_folds(hand)) return out;
  if (spec.palm_excursion || spec.palm_servo_torque) {
    const model::PalmGeometry g = model::make_palm_geometry(hand);
    const model::Servo& s = hand.servos[static_cast<size_t>(hand.servo_index(hand.palm.servo))];
    if (spec.palm_excursion) {
      const double release = model::full_release(g);
      const double avail = hand.palm.pulley_radius_m * s.travel_rad;
      out.push_back({"palm_excursion", release / avail - 1, release, avail, "m"});
    }
    if (spec.palm_servo_torque) {
      // The closed palm winds every spring furthest: the largest holding torque of the travel.
      const model::PalmEquilibrium eq = model::solve_palm_equilibrium(g, 0.0);
      out.push_back({"palm_servo_torque", eq.servo_torque_nm / s.stall_torque_nm - 1,
                     eq.servo_torque_nm, s.stall_torque_nm, "N·m"});
    }
  }
  return out;
}

std::vector<ConstraintValue> evaluate_constraints(const model::Hand& hand,
                                                  const ConstraintSpec& spec,
                                                  double tendon_tension_n,
                                                  const std::vector<int>& fingers_in,
                                                  const std::vector<ConstraintValue>* palm_values) {
  std::vector<ConstraintValue> out;
  std::vector<int> fingers = fingers_in;
  if (fingers.empty())
    for (size_t i = 0; i < hand.fingers.size(); ++i) fingers.push_back(static_cast<int>(i));

  if (spec.envelope) {
    const model::HandExtent e = model::hand_extent(hand);
    out.push_back({"envelope.length", e.length_m() / hand.envelope.length_m - 1, e.length_m(),
                   hand.envelope.length_m, "m"});
    out.push_back({"envelope.width", e.width_m() / hand.envelope.width_m - 1, e.width_m(),
                   hand.envelope.width_m, "m"});
    out.push_back({"envelope.thickness", e.thickness_m() / hand.envelope.thickness_m - 1,
                   e.thickness_m(), hand.envelope.thickness_m, "m"});
  }
  if (spec.tendon_tension) {
    for (int i : fingers) {
      const model::Finger& f = hand.fingers[static_cast<size_t>(i)];
      const model::Servo& s = hand.servos[static_cast<size_t>(hand.servo_index(f.servo))];
      const double limit =
          std::min(s.stall_torque_nm / f.tendon_pulley_radius_m, hand.control.max_tendon_tension_n);
      out.push_back({"tendon_tension[" + f.name + "]", tendon_tension_n / limit - 1,
                     tendon_tension_n, limit, "N"});
    }
  }
  if (palm_values) {
    out.insert(out.end(), palm_values->begin(), palm_values->end());
  } else {
    const auto p = palm_constraints(hand, spec);
    out.insert(out.end(), p.begin(), p.end());
  }
  if (spec.spring_stress != SpringStressScope::kNone) {
    for (const model::Finger& f : hand.fingers) {
      const auto& sp = f.base.spring;
      if (!sp.geometry) continue;
      const double wind = std::max(std::fabs(f.base.min_rad - sp.unloaded_angle_rad),
                                   std::fabs(f.base.max_rad - sp.unloaded_angle_rad));
      out.push_back(stress("spring_stress[fingers[" + f.name + "].base]", *sp.geometry, wind));
    }
    if (spec.spring_stress == SpringStressScope::kAll) {
      for (size_t k = 0; k < hand.palm.springs.size(); ++k) {
        const auto& ps = hand.palm.springs[k];
        if (!ps.spring.geometry) continue;
        const auto& fi = hand.palm.frames[static_cast<size_t>(hand.frame_index(ps.inner))];
        const auto& fo = hand.palm.frames[static_cast<size_t>(hand.frame_index(ps.outer))];
        // The relative angle φ_outer − φ_inner spans the closed and the open palm.
        const double closed = fo.abduction_min_rad - fi.abduction_min_rad;
        const double open = fo.abduction_max_rad - fi.abduction_max_rad;
        const double u = ps.spring.unloaded_angle_rad;
        const double wind = std::max(std::fabs(u - closed), std::fabs(u - open));
        out.push_back(stress("spring_stress[palm.springs[" + std::to_string(k) + "]]",
                             *ps.spring.geometry, wind));
      }
    }
  }
  for (size_t k = 0; k < spec.relations.size(); ++k) {
    const Relation& r = spec.relations[k];
    const double l = model::get_hand_parameter(hand, r.left);
    const double rr = r.scale * model::get_hand_parameter(hand, r.right) + r.offset;
    const double scale = std::max(std::fabs(rr), 1e-12);
    out.push_back({"relation[" + std::to_string(k) + "]: " + r.left +
                       " <= " + (r.scale != 1 ? std::to_string(r.scale) + "*" : "") + r.right +
                       (r.offset != 0 ? " + " + std::to_string(r.offset) : ""),
                   (l - rr) / scale, l, rr, "file unit"});
  }
  return out;
}

std::vector<std::string> unchecked_springs(const model::Hand& hand, const ConstraintSpec& spec) {
  std::vector<std::string> out;
  if (spec.spring_stress == SpringStressScope::kNone) return out;
  for (const auto& f : hand.fingers)
    if (!f.base.spring.geometry) out.push_back("fingers[" + f.name + "].base.spring");
  if (spec.spring_stress == SpringStressScope::kAll)
    for (size_t k = 0; k < hand.palm.springs.size(); ++k)
      if (!hand.palm.springs[k].spring.geometry)
        out.push_back("palm.springs[" + std::to_string(k) + "].spring");
  return out;
}

bool feasible(const std::vector<ConstraintValue>& c, double tolerance) {
  return std::all_of(c.begin(), c.end(), [&](const auto& v) { return v.g <= tolerance; });
}

double max_violation(const std::vector<ConstraintValue>& c) {
  double m = 0;
  for (const auto& v : c) m = std::max(m, v.g);
  return m;
}

}  // namespace foldhand::optimize
