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

Summary summarize_weighted(std::span<const double> values, std::span<const double> weights) {
  const bool equal =
      std::all_of(weights.begin(), weights.end(), [&](double w) { return w == weights.front(); });
  if (values.size() < 2 || weights.size() != values.size() || equal) return summarize(values);
  Summary s;
  s.count = values.size();
  std::vector<std::pair<double, double>> v;  // (value, weight), sorted by value
  v.reserve(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) v.emplace_back(values[i], weights[i]);
  std::sort(v.begin(), v.end());
  double wsum = 0, wx = 0, wlog = 0;
  bool nonpositive = false;
  for (const auto& [x, w] : v) {
    wsum += w;
    wx += w * x;
    if (x == 0) ++s.zeros;
    if (x > 0)
      wlog += w * std::log(x);
    else
      nonpositive = true;
  }
  s.mean = wx / wsum;
  s.geometric_mean = nonpositive ? 0.0 : std::exp(wlog / wsum);
  s.min = v.front().first;
  s.max = v.back().first;
  double ss = 0;
  for (const auto& [x, w] : v) ss += w * w * (x - s.mean) * (x - s.mean);
  s.mean_se = std::sqrt(ss) / wsum;
  // Type 7 generalised: x₍ᵢ₎ sits at rank (weight before it) / (W − w_last), which is i/(n − 1)
  // for equal weights; linear in between.
  const double span = wsum - v.back().second;
  auto pct = [&](double p) {
    double before = 0;
    for (std::size_t i = 0; i + 1 < v.size(); ++i) {
      const double a = before / span, b = (before + v[i].second) / span;
      if (p <= b)
        return b > a ? v[i].first + (p - a) / (b - a) * (v[i + 1].first - v[i].first) : v[i].first;
      before += v[i].second;
    }
    return v.back().first;
  };
  s.p10 = pct(0.10);
  s.p50 = pct(0.50);
  s.p90 = pct(0.90);
  return s;
}

double effective_sample_size(std::span<const double> weights) {
  double s = 0, s2 = 0;
  for (double w : weights) {
    s += w;
    s2 += w * w;
  }
  return s2 > 0 ? s * s / s2 : 0.0;
}

void QualityAccumulator::add(const GraspQuality& q, double weight) {
  ssv_.push_back(q.ssv);
  vm_.push_back(q.vm);
  isotropy_.push_back(q.isotropy);
  weight_.push_back(weight);
  if (q.epsilon_computed) {
    epsilon_.push_back(q.epsilon);
    epsilon_weight_.push_back(weight);
    epsilon_weight_sum_ += weight;
    if (q.force_closure) {
      ++force_closure_;
      force_closure_weight_ += weight;
    }
  }
}

void QualityAccumulator::add(const GraspMatrixMetrics& m, double weight) {
  ssv_.push_back(m.ssv);
  vm_.push_back(m.vm);
  isotropy_.push_back(m.isotropy);
  weight_.push_back(weight);
}

void QualityAccumulator::merge(const QualityAccumulator& other) {
  ssv_.insert(ssv_.end(), other.ssv_.begin(), other.ssv_.end());
  vm_.insert(vm_.end(), other.vm_.begin(), other.vm_.end());
  isotropy_.insert(isotropy_.end(), other.isotropy_.begin(), other.isotropy_.end());
  epsilon_.insert(epsilon_.end(), other.epsilon_.begin(), other.epsilon_.end());
  weight_.insert(weight_.end(), other.weight_.begin(), other.weight_.end());
  epsilon_weight_.insert(epsilon_weight_.end(), other.epsilon_weight_.begin(),
                         other.epsilon_weight_.end());
  epsilon_weight_sum_ += other.epsilon_weight_sum_;
  force_closure_weight_ += other.force_closure_weight_;
  force_closure_ += other.force_closure_;
}

QualityAggregate QualityAccumulator::summary() const {
  QualityAggregate a;
  a.instances = ssv_.size();
  a.ssv = summarize_weighted(ssv_, weight_);
  a.vm = summarize_weighted(vm_, weight_);
  a.isotropy = summarize_weighted(isotropy_, weight_);
  a.epsilon = summarize_weighted(epsilon_, epsilon_weight_);
  a.epsilon_instances = epsilon_.size();
  const bool unit = std::all_of(weight_.begin(), weight_.end(), [](double w) { return w == 1.0; });
  a.effective_instances = unit ? static_cast<double>(ssv_.size()) : effective_sample_size(weight_);
  if (!epsilon_.empty())
    a.force_closure_fraction =
        unit ? static_cast<double>(force_closure_) / static_cast<double>(epsilon_.size())
             : force_closure_weight_ / epsilon_weight_sum_;
  return a;
}

}  // namespace foldhand::model::grasp
