// Grasp instances per second: the matrix metrics (G Gᵀ + SSV + VM + isotropy) and the full quality
// with the Ferrari–Canny ε (Qhull in 6-D), for 6–10 contacts; and, for comparison, the same
// singular values through an explicit G and JacobiSVD.
#include <benchmark/benchmark.h>
#include <Eigen/SVD>
#include <random>
#include <vector>

#include "model/grasp/grasp_instance_quality.hpp"
#include "model/grasp/grasp_matrix.hpp"

namespace {

namespace grasp = foldhand::model::grasp;

// 256 contact sets of n contacts on a sphere of radius 4 cm, inward normals tilted at random
// (fixed seed, so every run times the same instances).
std::vector<grasp::ContactSet> instances(int n) {
  std::mt19937_64 rng(20261214);
  std::normal_distribution<double> g(0, 1);
  std::vector<grasp::ContactSet> sets(256);
  for (auto& cs : sets)
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3d d(g(rng), g(rng), g(rng));
      d.normalize();
      const Eigen::Vector3d tilt(0.2 * g(rng), 0.2 * g(rng), 0.2 * g(rng));
      cs.push_back({0.04 * d, (-d + tilt).normalized()});
    }
  return sets;
}

void BM_MatrixMetrics(benchmark::State& state) {
  const auto sets = instances(static_cast<int>(state.range(0)));
  std::size_t k = 0;
  for (auto _ : state) {
    const grasp::ContactSet& cs = sets[k++ & 255];
    benchmark::DoNotOptimize(grasp::grasp_matrix_metrics(cs, grasp::contact_centroid(cs)));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_MatrixMetrics)->Arg(6)->Arg(8)->Arg(10);

void BM_MatrixMetricsViaJacobiSvd(benchmark::State& state) {
  const auto sets = instances(static_cast<int>(state.range(0)));
  std::size_t k = 0;
  for (auto _ : state) {
    const grasp::ContactSet& cs = sets[k++ & 255];
    const grasp::GraspMatrix g = grasp::grasp_matrix(cs, grasp::contact_centroid(cs));
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(g);
    benchmark::DoNotOptimize(svd.singularValues().prod());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_MatrixMetricsViaJacobiSvd)->Arg(6)->Arg(8)->Arg(10);

void BM_QualityWithEpsilon(benchmark::State& state) {
  const auto sets = instances(static_cast<int>(state.range(0)));
  std::size_t k = 0;
  for (auto _ : state) {
    const grasp::ContactSet& cs = sets[k++ & 255];
    benchmark::DoNotOptimize(grasp::evaluate_grasp_quality(cs, grasp::contact_centroid(cs)));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_QualityWithEpsilon)->Arg(3)->Arg(6)->Arg(8)->Arg(10);

}  // namespace

BENCHMARK_MAIN();
