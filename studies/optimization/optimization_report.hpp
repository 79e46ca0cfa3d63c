#pragma once
// The outputs of `foldhand optimize` (optimize/search/design_optimizer.hpp): the optimised hand
// file (valid input to every command), result.json, a convergence plot and report.md/.html with
// the before/after table of parameters and metrics, the sampling error from replicates, the
// sensitivities at the optimum and real springs for optimised spring rates. Files are written
// atomically; the journal sits beside them.
#include <optional>
#include <string>
#include <vector>

#include "model/hand/hand.hpp"
#include "optimize/search/design_optimizer.hpp"
#include "optimize/sizing/sizing.hpp"
#include "optimize/spec/optimization_spec.hpp"

namespace foldhand::studies {

// A real spring for an optimised rate (optimize/springs/tuner.hpp), or why there is none.
struct SpringSuggestion {
  std::string path;
  double rate = 0;     // the optimised rate, in the path's unit
  std::string spring;  // "d 0.45 × OD 5.0 × 3.25 coils, music wire" or empty
  double rate_error = 0;
  double stress_margin = 0;
  std::string note;
};

std::vector<SpringSuggestion> suggest_springs(const model::Hand& start,
                                              const optimize::OptimizationSpec& spec,
                                              const optimize::OptimizationResult& result);

// Ipopt spring/tendon sizing of the optimised hand (optimize/sizing), with that hand's metrics on
// the same point set: the search evaluated designs at the start's rates and radii, so the sized
// hand is a further design, shown beside the optimised one rather than silently replacing it.
struct SizingOutcome {
  optimize::sizing::SizingResult result;
  std::vector<double> metrics;  // per objective term, same seed
  double objective = 0;         // normalised like the search's
  std::string error;            // when the sizing or the metrics failed
};

// Runs the sizing when spec.sizing.enabled (else nullopt).
std::optional<SizingOutcome> size_optimized_hand(const optimize::OptimizationSpec& spec,
                                                 const optimize::OptimizationResult& result,
                                                 const optimize::MetricFunction& metrics);

struct OptimizationOutputs {
  std::string hand_yaml, sized_hand_yaml, result_json, report_md, report_html, convergence_png;
};

// `hand_source`: where the start came from (a path or "<default>"); `hand_sha256` its hash.
OptimizationOutputs write_optimization_outputs(
    const std::string& out_dir, const optimize::OptimizationSpec& spec, const model::Hand& start,
    const std::string& hand_source, const std::string& hand_sha256,
    const optimize::OptimizationResult& result, const std::optional<SizingOutcome>& sizing = {});

// The in-sample and hold-out gains of the objective and of each term, the verdict, and what one
// evaluation costs (postures, mean seconds): a few lines for stderr at the end of a run; the
// report and result.json carry the same figures.
std::string holdout_summary_text(const optimize::OptimizationSpec& spec,
                                 const optimize::OptimizationResult& result);

// Mean seconds of the evaluations that sampled metrics (their journalled times), 0 if none.
double seconds_per_evaluation(const optimize::OptimizationResult& result);

// The result as JSON text (what result.json holds; `foldhand optimize --json` prints it).
std::string optimization_result_json(const optimize::OptimizationSpec& spec,
                                     const std::string& hand_source, const std::string& hand_sha256,
                                     const optimize::OptimizationResult& result,
                                     const std::vector<SpringSuggestion>& springs,
                                     const std::optional<SizingOutcome>& sizing = {});

}  // namespace foldhand::studies
