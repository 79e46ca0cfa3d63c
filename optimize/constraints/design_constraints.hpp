#pragma once
// Design constraints of a hand variant, each as g ≤ 0 in a dimensionless form (value/limit − 1,
// or a relation's difference over the right side's magnitude), so one tolerance fits all and
// NLopt's constrained methods see comparable scales:
//   envelope.{length,width,thickness}   hand_extent / hand.envelope − 1  (model/hand/hand_extent)
//   tendon_tension[finger]              T / min(stall torque / pulley radius, control's max T) − 1
//   palm_excursion                      full palm release / (palm pulley radius × travel) − 1
//   palm_servo_torque                   palm tendon torque at the closed palm / stall − 1
//   spring_stress[spring]               σ / allowable − 1 at the spring's worst wind-up (Wahl)
//   relation[k]                         (left − scale·right − offset) / max(|scale·right|, ε)
// Only torsion springs given by wire geometry have a stress; springs given by a rate are listed
// as not checked (the spring tuner names a real spring for them, within the allowable).
#include <string>
#include <vector>

#include "model/hand/hand.hpp"
#include "optimize/spec/optimization_spec.hpp"

namespace foldhand::optimize {

struct ConstraintValue {
  std::string name;
  double g = 0;      // ≤ 0 satisfied
  double value = 0;  // the physical quantity (SI) or the relation's left side (file unit)
  double limit = 0;  // its limit
  std::string unit;  // of value and limit
};

// `fingers`: the fingers whose tendons the objective loads (0-based); empty: all.
// `palm_values`: the palm constraints (palm_excursion, palm_servo_torque) computed once by the
// caller when no design variable touches the palm or its servo (they then cannot change, and the
// servo torque costs an equilibrium solve); null: computed here.
std::vector<ConstraintValue> evaluate_constraints(
    const model::Hand& hand, const ConstraintSpec& spec, double tendon_tension_n,
    const std::vector<int>& fingers, const std::vector<ConstraintValue>* palm_values = nullptr);

// The palm constraints alone (see above).
std::vector<ConstraintValue> palm_constraints(const model::Hand& hand, const ConstraintSpec& spec);

// Springs the stress constraint cannot check (given by a rate), for the report.
std::vector<std::string> unchecked_springs(const model::Hand& hand, const ConstraintSpec& spec);

// Feasible when every g ≤ tolerance.
bool feasible(const std::vector<ConstraintValue>& c, double tolerance = 1e-9);
double max_violation(const std::vector<ConstraintValue>& c);

}  // namespace foldhand::optimize
