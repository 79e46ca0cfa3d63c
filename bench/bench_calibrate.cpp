// Calibration throughput: 5 sensors × 20,000 samples each, every model fitted (Ceres, one residual
// block per sample), 5-fold cross-validation and model selection — the `--model auto` path of
// `foldhand calibrate fit`. The records come from the documented generator
// (calibrate/generator.hpp).
#include <benchmark/benchmark.h>

#include "calibrate/fit.hpp"
#include "calibrate/generator.hpp"
#include "calibrate/preprocess.hpp"
#include "model/hand/default_hand.hpp"

using namespace foldhand::calibrate;

namespace {

std::vector<SensorSeries> make_records(int sensors, int samples) {
  std::vector<SensorSeries> out;
  for (int k = 0; k < sensors; ++k) {
    GeneratorOptions o;
    o.seed = 100 + k;
    o.conditioning_cycles = 0;
    o.cycles = 1000;  // truncated below
    o.sample_rate_hz = 50;
    GeneratedRecord r = generate_record(o);
    SensorSeries s;
    s.sensor = "s" + std::to_string(k);
    s.time_s.assign(r.time_s.begin(), r.time_s.begin() + samples);
    s.force_n.assign(r.force_n.begin(), r.force_n.begin() + samples);
    s.adc.assign(r.adc.begin(), r.adc.begin() + samples);
    preprocess(s, 12, {});
    out.push_back(std::move(s));
  }
  return out;
}

void BM_FitAuto(benchmark::State& state) {
  const auto records = make_records(5, static_cast<int>(state.range(0)));
  const auto fe = foldhand::model::default_hand().sensors.front().front_end;
  FitOptions opt;
  opt.loss = static_cast<LossKind>(state.range(1));
  for (auto _ : state) {
    for (const auto& s : records) {
      SensorFit f = fit_sensor(s, fe, opt);
      benchmark::DoNotOptimize(f.calibration.parameters.data());
    }
  }
  state.SetLabel("5 sensors, loss " + loss_name(opt.loss));
}

}  // namespace

BENCHMARK(BM_FitAuto)
    ->Args({20000, 0})
    ->Args({20000, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

BENCHMARK_MAIN();
