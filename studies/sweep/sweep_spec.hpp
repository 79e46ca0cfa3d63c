#pragma once
// A design sweep over hand parameters (issue #7): which parameters vary, over which design, and
// which metrics each point is evaluated for. The spec file (YAML, format in studies/README.md):
//
//   hand: ../hands/my_hand.yaml      # optional, relative to the spec file; default hand otherwise
//   design: grid                     # or sobol
//   points: 64                       # sobol only (2^m keeps the Sobol' balance)
//   design_seed: 7                   # sobol only: the scrambling of the design (default 1)
//   parameters:
//     - {path: "fingers[index].phalanges[0].length_mm", min: 35, max: 50, steps: 4}  # steps: grid
//     - {name: bases_y_shift_mm, shift: ["fingers[index].mount.position_mm[1]", …], min: -20,
//        max: 0, steps: 3}       # several numbers moved together by the same offset
//   metrics:
//     - {metric: eta, config: [1, 2, 3], palm: folding}
//   samples: 16384                   # grasp postures per (Ω, palm) analysis
//   seed: 1                          # grasp posture sampling seed (common random numbers)
//   replicates: 4                    # optional
//
// Point i of the design is a pure function of (spec, i), so any process can compute any point:
// that is what lets shards run independently and a stopped run resume.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "model/hand/hand.hpp"
#include "model/hand/hand_parameter.hpp"
#include "optimize/objective/design_metrics.hpp"

namespace foldhand::studies::sweep {

enum class Design { kGrid, kSobol };
const char* design_name(Design d);

struct SweepParameter {
  // The parameter's identity and results column: a hand-file key path
  // (model/hand/hand_parameter.hpp), its unit in its name; for a shift, the entry's `name`.
  std::string path;
  // A shift: each of these key paths (one unit, the one `name` ends in) is set to its value in
  // the sweep's hand plus the swept value, so one parameter moves several numbers together
  // (e.g. every finger base nearer the fan axis). Empty: `path` itself is set to the value.
  std::vector<std::string> shift;
  double min = 0, max = 0;
  int steps = 0;  // grid levels (≥ 1); 0 for sobol
  int line = 0;   // where the entry was written (for errors about this parameter later)
};

struct SweepSpec {
  std::string file;       // the spec's path, for messages
  std::string hand_file;  // resolved relative to the spec's folder; empty: the default hand
  Design design = Design::kGrid;
  uint64_t points = 0;  // sobol: as written; grid: the product of the steps
  uint64_t design_seed = 1;
  std::vector<SweepParameter> parameters;
  std::vector<optimize::MetricSpec> metrics;
  uint64_t samples = 1u << 14;
  uint64_t seed = 1;
  int replicates = 4;
};

// The `hand:` entry of a spec file, resolved relative to the spec's folder ("" when absent), so
// the caller can load the hand the paths are checked against. Throws InputError.
std::string read_spec_hand_path(const std::string& spec_path);

// Parses and validates a spec against `hand`: unknown or duplicated keys, paths that are not
// numbers of the hand, min ≥ max, steps < 1, keys of the other design, empty lists. Every error is
// an InputError naming the file, the line and the key (e.g. `parameters[1].min`).
SweepSpec parse_sweep_spec(const std::string& text, const std::string& file,
                           const model::Hand& hand);
SweepSpec load_sweep_spec(const std::string& path, const model::Hand& hand);

// Everything that determines the results (not the hand path: the hand enters by its hash), in a
// fixed key order; its sha256 identifies the sweep in every shard's files.
nlohmann::ordered_json spec_canonical_json(const SweepSpec& spec);
std::string spec_sha256(const SweepSpec& spec);

// Number of design points and the parameter values of point i (in the parameters' file units).
// Grid: row-major, the first parameter varying slowest; level k of n is min + k (max−min)/(n−1)
// (n = 1: min). Sobol: min + u (max−min), u the i-th scrambled Sobol' point of design_seed.
uint64_t design_size(const SweepSpec& spec);
std::vector<double> design_point(const SweepSpec& spec, uint64_t index);

// The hand-file values a design point sets on `hand` (the sweep's hand): one per plain parameter,
// one per path of a shift (the path's value in `hand` plus the parameter's value).
std::vector<model::HandParameterValue> point_hand_values(const SweepSpec& spec,
                                                         const model::Hand& hand,
                                                         const std::vector<double>& values);

}  // namespace foldhand::studies::sweep
