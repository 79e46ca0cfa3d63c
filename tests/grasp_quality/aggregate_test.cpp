// MSSV/MVM aggregates (Eq. 7–8), geometric means and type-7 percentiles against hand values.
#include <gtest/gtest.h>
#include <cmath>
#include <random>
#include <vector>

#include "model/grasp/quality_aggregate.hpp"

namespace foldhand::model::grasp {
namespace {

TEST(Percentile, Type7OnOneToTen) {
  // x = 1..10, h = 9p: p10 → h = 0.9 → 1 + 0.9 = 1.9; p50 → 4.5 → 5.5; p90 → 8.1 → 9.1
  // (numpy.percentile([1..10], [10, 50, 90]) gives the same).
  std::vector<double> x = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  EXPECT_NEAR(percentile_sorted(x, 0.10), 1.9, 1e-12);
  EXPECT_NEAR(percentile_sorted(x, 0.50), 5.5, 1e-12);
  EXPECT_NEAR(percentile_sorted(x, 0.90), 9.1, 1e-12);
  EXPECT_EQ(percentile_sorted(x, 0.0), 1.0);
  EXPECT_EQ(percentile_sorted(x, 1.0), 10.0);
  const std::vector<double> one = {3.5};
  EXPECT_EQ(percentile_sorted(one, 0.9), 3.5);
  EXPECT_EQ(percentile_sorted({}, 0.5), 0.0);
}

TEST(Summary, MeansPercentilesAndZeros) {
  const std::vector<double> v = {4, 1, 2};  // unsorted on purpose
  const Summary s = summarize(v);
  EXPECT_EQ(s.count, 3u);
  EXPECT_NEAR(s.mean, 7.0 / 3.0, 1e-15);
  EXPECT_NEAR(s.geometric_mean, 2.0, 1e-14);  // (1·2·4)^{1/3}
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 4.0);
  EXPECT_NEAR(s.p50, 2.0, 1e-15);
  EXPECT_NEAR(s.p10, 1.2, 1e-15);  // h = 0.2 between 1 and 2
  EXPECT_NEAR(s.p90, 3.6, 1e-15);  // h = 1.8 between 2 and 4
  EXPECT_EQ(s.zeros, 0u);
  const std::vector<double> z = {0.0, 2.0, 8.0};
  const Summary sz = summarize(z);
  EXPECT_EQ(sz.geometric_mean, 0.0);
  EXPECT_EQ(sz.zeros, 1u);
  EXPECT_NEAR(sz.mean, 10.0 / 3.0, 1e-15);
  const Summary empty = summarize({});
  EXPECT_EQ(empty.count, 0u);
  EXPECT_EQ(empty.mean, 0.0);
}

TEST(QualityAccumulator, MssvMvmAreArithmeticMeansAndMergeIsConcatenation) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.01, 0.08);
  QualityAccumulator all, left, right;
  double sum_ssv = 0, sum_vm = 0;
  int closures = 0;
  const int n = 101;
  for (int i = 0; i < n; ++i) {
    GraspQuality q;
    q.ssv = u(rng);
    q.vm = u(rng) * u(rng);
    q.isotropy = q.ssv / 1.7;
    q.epsilon_computed = true;
    q.force_closure = i % 3 == 0;
    q.epsilon = q.force_closure ? u(rng) : 0.0;
    closures += q.force_closure;
    sum_ssv += q.ssv;
    sum_vm += q.vm;
    all.add(q);
    (i < 40 ? left : right).add(q);
  }
  left.merge(right);
  const QualityAggregate a = all.summary(), b = left.summary();
  EXPECT_EQ(a.instances, static_cast<std::size_t>(n));
  EXPECT_NEAR(a.ssv.mean, sum_ssv / n, 1e-15);  // MSSV, Eq. 7
  EXPECT_NEAR(a.vm.mean, sum_vm / n, 1e-15);    // MVM, Eq. 8
  EXPECT_NEAR(a.force_closure_fraction, static_cast<double>(closures) / n, 1e-15);
  EXPECT_EQ(a.epsilon_instances, static_cast<std::size_t>(n));
  EXPECT_EQ(a.epsilon.zeros, static_cast<std::size_t>(n - closures));
  EXPECT_NEAR(b.ssv.mean, a.ssv.mean, 1e-15);
  EXPECT_EQ(b.ssv.p10, a.ssv.p10);
  EXPECT_EQ(b.vm.p90, a.vm.p90);
  EXPECT_NEAR(b.vm.geometric_mean, a.vm.geometric_mean, 1e-15);
  EXPECT_LE(a.vm.geometric_mean, a.vm.mean);  // AM–GM
}

TEST(QualityAccumulator, MatrixOnlyInstancesLeaveEpsilonEmpty) {
  QualityAccumulator acc;
  GraspMatrixMetrics m;
  m.ssv = 0.03;
  m.vm = 0.002;
  acc.add(m);
  acc.add(m);
  const QualityAggregate a = acc.summary();
  EXPECT_EQ(a.instances, 2u);
  EXPECT_EQ(a.epsilon_instances, 0u);
  EXPECT_EQ(a.force_closure_fraction, 0.0);
  EXPECT_NEAR(a.ssv.geometric_mean, 0.03, 1e-15);
}

}  // namespace
}  // namespace foldhand::model::grasp

using namespace foldhand::model::grasp;

// Importance-weighted summaries (quality_aggregate.hpp): equal weights give the plain summary bit
// for bit; integer weights give the mean and geometric mean of the values repeated that often,
// and the self-normalised standard error √(Σ w²(x − m)²)/Σ w.
TEST(QualityAggregate, WeightedSummaryReducesToPlainAndToRepetition) {
  const std::vector<double> x = {0.3, 0.1, 0.7, 0.2, 0.9, 0.4};
  const std::vector<double> ones(x.size(), 2.5);
  const Summary a = summarize(x), b = summarize_weighted(x, ones);
  EXPECT_EQ(a.mean, b.mean);
  EXPECT_EQ(a.mean_se, b.mean_se);
  EXPECT_EQ(a.p50, b.p50);
  const std::vector<double> w = {1, 3, 2, 1, 1, 2};
  std::vector<double> rep;
  for (size_t i = 0; i < x.size(); ++i)
    for (int k = 0; k < static_cast<int>(w[i]); ++k) rep.push_back(x[i]);
  const Summary r = summarize(rep), s = summarize_weighted(x, w);
  EXPECT_NEAR(s.mean, r.mean, 1e-15);
  EXPECT_NEAR(s.geometric_mean, r.geometric_mean, 1e-15);
  double wsum = 0, ss = 0;
  for (size_t i = 0; i < x.size(); ++i) wsum += w[i];
  for (size_t i = 0; i < x.size(); ++i) ss += w[i] * w[i] * (x[i] - r.mean) * (x[i] - r.mean);
  EXPECT_NEAR(s.mean_se, std::sqrt(ss) / wsum, 1e-15);
  EXPECT_EQ(s.min, 0.1);
  EXPECT_EQ(s.max, 0.9);
  EXPECT_NEAR(effective_sample_size(w), 100.0 / 20.0, 1e-12);  // (Σw)² / Σw² = 10² / 20
}
