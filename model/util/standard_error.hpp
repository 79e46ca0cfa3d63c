#pragma once
// Standard error of the mean of independent replicate estimates: sd / √R (0 for R < 2).
#include <cmath>
#include <vector>

namespace foldhand::model::inline util {

inline double standard_error(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  double mean = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double ss = 0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return std::sqrt(ss / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()));
}

}  // namespace foldhand::model::inline util
