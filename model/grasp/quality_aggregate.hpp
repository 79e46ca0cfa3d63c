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

#include "model/grasp/grasp_quality.hpp"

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

struct QualityAggregate {
  std::size_t instances = 0;
  Summary ssv;  // ssv.mean is MSSV (Eq. 7)
  Summary vm;   // vm.mean is MVM (Eq. 8)
  Summary isotropy;
  Summary epsilon;  // over the instances whose ε was computed
  std::size_t epsilon_instances = 0;
  double force_closure_fraction = 0;  // of the instances whose ε was computed
};

// Collects per-instance metrics; keeps the values (percentiles need them). merge() combines
// accumulators filled by separate threads; the result is independent of the merge order except
// for floating-point summation order.
class QualityAccumulator {
 public:
  void add(const GraspQuality& q);
  void add(const GraspMatrixMetrics& m);
  void merge(const QualityAccumulator& other);
  std::size_t size() const { return ssv_.size(); }
  QualityAggregate summary() const;

 private:
  std::vector<double> ssv_, vm_, isotropy_, epsilon_;
  std::size_t force_closure_ = 0;
};

}  // namespace foldhand::model::grasp
