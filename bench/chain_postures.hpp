#pragma once
// The postures the chain benchmarks share (bench_model's chain_*, bench_kdl): n joint vectors of
// kMaxDofs slots, every slot uniform in [0, 1.5) rad from one seed, so every program times the
// same postures.
#include <random>
#include <vector>

#include "model/kinematics/jacobian.hpp"

namespace foldhand::bench {

inline std::vector<double> chain_postures(int n) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0, 1.5);
  std::vector<double> q(static_cast<size_t>(n * foldhand::model::kMaxDofs));
  for (double& v : q) v = u(rng);
  return q;
}

}  // namespace foldhand::bench
