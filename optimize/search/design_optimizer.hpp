#pragma once
// The design optimiser: NLopt global search, then derivative-free local refinement, over the
// spec's variables (optimize/spec/optimization_spec.hpp), maximising the spec's objective under
// its constraints, with every evaluation journalled (journal.hpp) so a stopped run resumes to the
// identical result. After the search: the objective's sampling error at the start and at the
// optimum from replicate point sets (other seeds), and one-at-a-time sensitivities at the optimum.
//
// Search space: NLopt works on u ∈ [0, 1]ⁿ, x = min + u (max − min), so every variable has the
// same scale whatever its unit. Constraints: GN_ISRES and LN_COBYLA take them natively (each g ≤ 0
// as an NLopt inequality); the other methods see a penalty instead — an infeasible design scores
// −1 − 10 Σ max(0, g) without evaluating its metrics (a feasible one scores ≥ 0, metrics being
// ≥ 0), so feasible designs always rank first. Whatever the method, the result is the best
// *feasible* design evaluated, and the start is evaluated first (it is feasible: the spec reader
// and run_optimization refuse an infeasible start), so the result is never worse than the start
// on the same point set.
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "model/hand/hand.hpp"
#include "optimize/search/journal.hpp"
#include "optimize/spec/optimization_spec.hpp"

namespace foldhand::optimize {

// The metrics of a hand, one per objective term, for a sampling seed. Production code uses
// grasp_metric_function(); tests plug in analytic functions to run the same plumbing.
using MetricFunction = std::function<std::vector<double>(const model::Hand&, uint64_t seed)>;

// η/MSSV/MVM by evaluate_metrics with the spec's sampling; reuses one palm fold table for every
// design when no variable touches the palm.
MetricFunction grasp_metric_function(const model::Hand& start, const OptimizationSpec& spec,
                                     int threads = 0);

struct OptimizeOptions {
  std::string journal_path;  // empty: no journal (no resume)
  bool resume = false;
  bool progress = true;                          // one line per evaluation on stderr
  const std::atomic<bool>* stop_flag = nullptr;  // set (e.g. by SIGINT) to stop cleanly
  std::string hand_sha256;                       // for the journal header
  // Seconds on a monotonic clock, read for max_wall_s, the progress estimate and the recorded
  // timings; empty: std::chrono::steady_clock. Tests inject one so a budget never depends on how
  // fast an evaluation happens to be.
  std::function<double()> clock;
};

struct Sensitivity {
  std::string path;
  double x = 0, h_minus = 0, h_plus = 0;  // x* and the actual steps taken (file unit)
  double f_minus = 0, f_plus = 0;         // objective at x* − h_minus, x* + h_plus
  bool feasible_minus = false, feasible_plus = false;
  double derivative = 0;  // df/dx per file unit (central, or one-sided at a bound)
  double elasticity = 0;  // derivative · x* / f*
};

struct ReplicateSummary {
  std::vector<double> objective;  // per seed: the fixed seed first, then seed+1 …
  double mean = 0, sd = 0;
  std::vector<double> metric_mean, metric_sd;  // per objective term
};

struct OptimizationResult {
  std::vector<double> x_start, x_best;  // file units
  Evaluation start, best;
  model::Hand best_hand;
  std::vector<double> reference;  // per term: the start's metric (normalisation), 1 if none
  std::vector<Evaluation> history;
  ReplicateSummary start_replicates, best_replicates;
  std::vector<Sensitivity> sensitivities;
  int evaluations = 0;      // in history
  int replayed = 0;         // answered from the journal
  double wall_s = 0;        // this process's time
  std::string stop_reason;  // "completed" | "wall-time budget" | "stopped"
  bool stopped = false;     // interrupted: the result is partial, resume to finish
};

// Throws InputError when the start is infeasible (naming the violated constraints) or a term is
// zero at the start with normalise on.
OptimizationResult run_optimization(const model::Hand& start, const OptimizationSpec& spec,
                                    const MetricFunction& metrics, const OptimizeOptions& options);

// The fingers the objective's configurations load (0-based), for the tendon constraint.
std::vector<int> objective_fingers(const OptimizationSpec& spec);

}  // namespace foldhand::optimize
