#pragma once
// The design optimiser: NLopt global search, then derivative-free local refinement, over the
// spec's variables (optimize/spec/optimization_spec.hpp), maximising the spec's objective under
// its constraints, with every evaluation journalled (journal.hpp) so a stopped run resumes to the
// identical result. After the search: the objective's sampling error at the start and at the
// optimum from replicate point sets (other seeds), the start and the optimum re-evaluated on
// independent hold-out point sets (HoldoutSummary), and one-at-a-time sensitivities at the
// optimum. All of these are journalled evaluations too, so a run stopped among them resumes to the
// same numbers.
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
#include <cstdint>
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

// The hold-out check (issue 18 aim 5): the search compares designs on one fixed point set, so the
// design it returns is partly chosen for how that set happens to treat it (the winner's curse).
// After the search the start and the optimum are evaluated again on `sampling.holdout_factor`
// further point sets of `samples` postures each, seeded from holdout_seed() — a set the search
// never saw — and the gain is measured there. Each set is the same estimator as the search's (same
// postures per set, so η's hull-of-N bias is the same), and the sets are independent
// randomisations, so the spread across sets is an honest standard error for every metric, η
// included (it is a ratio of hull volumes, not a mean).
struct HoldoutTerm {
  double start_mean = 0, start_se = 0;  // over the sets; se = sd / √sets
  double best_mean = 0, best_se = 0;
  double gain = 0;            // best_mean − start_mean
  double gain_se = 0;         // √(start_se² + best_se²): the combined SE (ignores the positive
                              // correlation of the paired sets, so it overstates the error)
  double gain_se_paired = 0;  // sd of the per-set gains / √sets
  double one_set_sd = 0;      // sd of the per-set gains: the error of a gain measured on one set
  double in_sample_gain = 0;  // the same difference on the search's own point set
};

struct HoldoutSummary {
  uint64_t seed = 0;            // the first set's seed, derived from sampling.seed
  std::vector<uint64_t> seeds;  // one per set: seed, seed + 1, …
  uint64_t samples_per_set = 0, samples = 0;
  std::vector<double> start_objective, best_objective;  // per set, normalised like the search
  HoldoutTerm objective;
  std::vector<HoldoutTerm> metrics;  // per objective term, raw metric values
  bool holds = false;  // objective.gain > 2 objective.gain_se: the optimum beats the start here
  std::string error;   // a hold-out evaluation failed (its model error); no statistics then
};

// The first hold-out seed: a SplitMix64 hash of the run's seed, moved on should any of the
// `sets` seeds from it coincide with a seed the run uses (sampling.seed … seed + replicates), so
// the hold-out point sets are disjoint from the run's by construction.
uint64_t holdout_seed(const SamplingSpec& sampling);

// Postures one evaluation samples: `samples` per distinct (configuration, palm) of the objective.
uint64_t postures_per_evaluation(const OptimizationSpec& spec);

struct OptimizationResult {
  std::vector<double> x_start, x_best;  // file units
  Evaluation start, best;
  model::Hand best_hand;
  std::vector<double> reference;  // per term: the start's metric (normalisation), 1 if none
  std::vector<Evaluation> history;
  ReplicateSummary start_replicates, best_replicates;
  HoldoutSummary holdout;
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
