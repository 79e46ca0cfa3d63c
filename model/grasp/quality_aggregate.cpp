#include "model/grasp/quality_aggregate.hpp"

#include <algorithm>
#include <cmath>

namespace foldhand::model::grasp {

double percentile_sorted(std::span<const double> sorted, double p) {
  if (sorted.empty()) return 0.0;
  p = std::clamp(p, 0.0, 1.0);
  const double h = static_cast<double>(sorted.size() - 1) * p;
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

Summary summarize(std::span<const double> values) {
  Summary s;
  s.count = values.size();
  if (values.empty()) return s;
  std::vector<double> v(values.begin(), values.end());
  std::sort(v.begin(), v.end());
  double sum = 0, log_sum = 0;
  bool nonpositive = false;
  for (double x : v) {
    sum += x;
    if (x == 0) ++s.zeros;
    if (x > 0)
      log_sum += std::log(x);
    else
      nonpositive = true;
  }
  const double n = static_cast<double>(v.size());
  s.mean = sum / n;
  s.geometric_mean = nonpositive ? 0.0 : std::exp(log_sum / n);
  s.min = v.front();
  s.max = v.back();
  s.p10 = percentile_sorted(v, 0.10);
  s.p50 = percentile_sorted(v, 0.50);
  s.p90 = percentile_sorted(v, 0.90);
  if (v.size() > 1) {
    double ss = 0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.mean_se = std::sqrt(ss / (n - 1) / n);
  }
  return s;
}

void QualityAccumulator::add(const GraspQuality& q) {
  ssv_.push_back(q.ssv);
  vm_.push_back(q.vm);
  isotropy_.push_back(q.isotropy);
  if (q.epsilon_computed) {
    epsilon_.push_back(q.epsilon);
    if (q.force_closure) ++force_closure_;
  }
}

void QualityAccumulator::add(const GraspMatrixMetrics& m) {
  ssv_.push_back(m.ssv);
  vm_.push_back(m.vm);
  isotropy_.push_back(m.isotropy);
}

void QualityAccumulator::merge(const QualityAccumulator& other) {
  ssv_.insert(ssv_.end(), other.ssv_.begin(), other.ssv_.end());
  vm_.insert(vm_.end(), other.vm_.begin(), other.vm_.end());
  isotropy_.insert(isotropy_.end(), other.isotropy_.begin(), other.isotropy_.end());
  epsilon_.insert(epsilon_.end(), other.epsilon_.begin(), other.epsilon_.end());
  force_closure_ += other.force_closure_;
}

QualityAggregate QualityAccumulator::summary() const {
  QualityAggregate a;
  a.instances = ssv_.size();
  a.ssv = summarize(ssv_);
  a.vm = summarize(vm_);
  a.isotropy = summarize(isotropy_);
  a.epsilon = summarize(epsilon_);
  a.epsilon_instances = epsilon_.size();
  a.force_closure_fraction =
      epsilon_.empty() ? 0.0
                       : static_cast<double>(force_closure_) / static_cast<double>(epsilon_.size());
  return a;
}

}  // namespace foldhand::model::grasp
