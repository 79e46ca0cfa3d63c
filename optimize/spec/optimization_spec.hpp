#pragma once
// The optimisation spec (YAML; documented in optimize/README.md): design variables named by their
// hand-file key path with bounds in the key's unit, an objective (a weighted sum of η, MSSV, MVM
// terms over chosen configurations, each normalised by the starting design's value, or one metric
// alone), constraints, the NLopt algorithms and budget, and the sampling that makes the objective
// deterministic (a fixed scrambled-Sobol point set: common random numbers).
//
// Every error names the spec file, the line and the key. Paths are checked against the hand
// (model/hand/hand_parameter.hpp) when the spec is read.
#include <cstdint>
#include <string>
#include <vector>

#include "model/hand/hand.hpp"
#include "optimize/objective/design_metrics.hpp"

namespace foldhand::optimize {

struct DesignVariable {
  std::string path;         // hand-file key path, e.g. fingers[index].phalanges[0].length_mm
  double min = 0, max = 0;  // in the key's unit
  int line = 0;             // where the spec declares it (for messages)
};

struct ObjectiveTerm {
  MetricSpec metric;
  double weight = 1;
};

// left ≤ scale · right + offset (offset in the keys' unit), e.g. distal ≤ proximal.
struct Relation {
  std::string left, right;
  double scale = 1, offset = 0;
  int line = 0;
};

enum class SpringStressScope { kNone, kFingers, kAll };

struct ConstraintSpec {
  bool envelope = true;           // reference-posture extent within hand.envelope
  bool tendon_tension = true;     // finger tendon tension within stall torque / pulley radius
  bool palm_excursion = true;     // full palm release within palm pulley radius × servo travel
  bool palm_servo_torque = true;  // palm tendon torque at the closed palm within stall torque
  SpringStressScope spring_stress = SpringStressScope::kAll;  // torsion springs by geometry
  std::vector<Relation> relations;
};

struct AlgorithmSpec {
  std::string global = "GN_ISRES";  // GN_ISRES | GN_CRS2_LM | GN_DIRECT_L | GN_MLSL_LDS | none
  std::string local = "LN_COBYLA";  // LN_BOBYQA | LN_COBYLA | none (also MLSL's local method)
  int global_evaluations = 60;
  int local_evaluations = 40;
  double max_wall_s = 0;  // 0: no wall-time limit
  uint64_t seed = 1;      // NLopt's stochastic methods
  double local_xtol_rel = 1e-3;
  double population = 0;  // ISRES/CRS2 population; 0: NLopt's default
};

struct SamplingSpec {
  uint64_t samples = 8192;  // grasp postures per configuration and evaluation
  uint64_t seed = 1;        // the fixed point set
  int replicates = 4;       // extra seeds for the sampling error at the start and optimum
  // Hold-out re-evaluation of the start and the optimum: this many independent point sets of
  // `samples` postures each (seeds derived from `seed`, disjoint from the run's), ≥ 4.
  int holdout_factor = 4;
  int palm_table_rows = 17;  // fold-table rows per folding evaluation
  double tendon_tension_n = 5.0;
};

struct SensitivitySpec {
  bool enabled = true;
  double step_fraction = 0.05;  // of each variable's range
};

// Spring/tendon sizing of the optimised hand by Ipopt (optimize/sizing/sizing.hpp), for the
// fingers the objective loads.
struct SizingSpec {
  bool enabled = true;
  double fingertip_force_n = 2.0;  // the sizing's fingertip force target
  double closing_margin = 0.1;     // proximal-first margin
};

struct OptimizationSpec {
  std::string source;       // file name, for messages
  std::string text_sha256;  // of the spec text: the journal refuses another spec
  std::string hand_file;    // optional `hand:` (relative to the spec's folder)
  std::vector<DesignVariable> variables;
  std::vector<ObjectiveTerm> objective;
  bool normalise = true;  // divide each term by its value at the start
  ConstraintSpec constraints;
  AlgorithmSpec algorithm;
  SamplingSpec sampling;
  SensitivitySpec sensitivity;
  bool propose_springs = true;  // name real springs for optimised spring rates
  SizingSpec sizing;
};

// Reads `hand:` only (the hand is needed to check paths); empty when absent.
std::string spec_hand_file(const std::string& text, const std::string& source);

// Parses and checks a spec against `hand`. Throws InputError naming source, line and key.
OptimizationSpec parse_optimization_spec(const std::string& text, const std::string& source,
                                         const model::Hand& hand);

}  // namespace foldhand::optimize
