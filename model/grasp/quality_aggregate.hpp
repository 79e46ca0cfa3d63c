#pragma once
// Aggregates of grasp metrics over the instances of a grasp configuration Ω (Sec. III.B):
// MSSV = (1/N) Σ SSV(G_n) (Eq. 7) and MVM = (1/N) Σ VM(G_n) (Eq. 8) are the arithmetic means;
// beside them the geometric mean and the 10/50/90 % percentiles, because SSV and VM are skewed
// (VM ∝ length³) and a mean alone hides a tail of near-degenerate grasps.
//
// Percentile definition: linear interpolation between order statistics x₍₀₎ ≤ … ≤ x₍ₙ₋₁₎ at
// rank h = (n − 1)·p — Hyndman & Fan's type 7, the default of R and NumPy:
//     P(p) = x₍⌊h⌋₎ + (h − ⌊h⌋)(x₍⌊h⌋+1₎ − x₍⌊h⌋₎).
// Geometric mean exp(mean log x) over all values; it is 0 when any value is 0 (the limit), and
// `zeros` says how many were.
#include <cstddef>
#include <span>
#include <vector>

#include "model/grasp/grasp_instance_quality.hpp"

namespace foldhand::model::grasp {

struct Summary {
  std::size_t count = 0;
  std::size_t zeros = 0;  // values exactly 0 (degenerate instances)
  double mean = 0;
  // Standard error of the mean, sample sd / √count (0 for fewer than two values). The instances
  // of a Sobol' point set are not independent draws, so this is the plain-Monte-Carlo error, an
  // upper estimate for a scrambled net; trend verdicts use it (studies/table1/).
  double mean_se = 0;
  double geometric_mean = 0;
  double min = 0;
  double p10 = 0;
  double p50 = 0;
  double p90 = 0;
  double max = 0;
};

// Type-7 percentile of sorted values, p ∈ [0, 1]. 0 for an empty span.
double percentile_sorted(std::span<const double> sorted, double p);

// Summary of values in any order. The metrics are ≥ 0; should a value be ≤ 0 the geometric mean
// is reported as 0 (never NaN). All fields zero for no values.
Summary summarize(std::span<const double> values);

// Importance-weighted summary (self-normalised, Hesterberg 1995; Owen, "Monte Carlo theory,
// methods and examples", §9.2): values x_i drawn from a proposal q with weights w_i ∝ p/q,
//   mean = Σ w x / Σ w,  mean_se = √(Σ w² (x − mean)²) / Σ w   (delta method),
//   geometric mean = exp(Σ w log x / Σ w),
// percentiles from the weighted empirical CDF (the value where the cumulative weight, counted to
// each sorted value's midpoint, reaches p; linear between midpoints). With all weights equal it
// returns exactly summarize(values). `weights` has values.size() entries, each > 0.
Summary summarize_weighted(std::span<const double> values, std::span<const double> weights);

// Kish's effective sample size (Σ w)² / Σ w²: how many equally weighted draws the weighted set is
// worth (the count for unit weights).
double effective_sample_size(std::span<const double> weights);

struct QualityAggregate {
  std::size_t instances = 0;
  Summary ssv;  // ssv.mean is MSSV (Eq. 7)
  Summary vm;   // vm.mean is MVM (Eq. 8)
  Summary isotropy;
  Summary epsilon;  // over the instances whose ε was computed
  std::size_t epsilon_instances = 0;
  double force_closure_fraction = 0;  // of the instances whose ε was computed
  double effective_instances = 0;     // Kish's ESS of the instances' weights (= instances if 1)
};

// Collects per-instance metrics; keeps the values (percentiles need them). merge() combines
// accumulators filled by separate threads; the result is independent of the merge order except
// for floating-point summation order. An instance drawn by importance sampling carries its weight
// p/q (grasp_workspace.cpp's adaptive estimator); when every weight is 1 the summary is the plain
// one, bit for bit.
class QualityAccumulator {
 public:
  void add(const GraspQuality& q, double weight = 1.0);
  void add(const GraspMatrixMetrics& m, double weight = 1.0);
  void merge(const QualityAccumulator& other);
  std::size_t size() const { return ssv_.size(); }
  QualityAggregate summary() const;

 private:
  std::vector<double> ssv_, vm_, isotropy_, epsilon_;
  std::vector<double> weight_, epsilon_weight_;
  double force_closure_weight_ = 0, epsilon_weight_sum_ = 0;
  std::size_t force_closure_ = 0;
};

}  // namespace foldhand::model::grasp
