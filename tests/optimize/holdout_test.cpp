// The hold-out check of every optimisation run (issue 18 aim 5): the start and the optimum are
// re-evaluated on independent point sets the search never saw, and the gain is measured there.
//
// What is independent of the code under test: the hold-out values are recomputed here by calling
// the metric function at the recorded seeds directly, and the statistics by their textbook
// formulas; an objective of pure noise (nothing to find) must show an in-sample gain — the
// search picks the luckiest design on its own point set — and none out of sample; and the
// shipped example examples/optimize/fingers_123.yaml, with its own budget and sampling, must keep
// its gain out of sample.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>

#include "model/hand/default_hand.hpp"
#include "model/hand/hand_parameter.hpp"
#include "model/io/atomic_file.hpp"
#include "model/io/input_error.hpp"
#include "model/sampling/unit_cube_sampler.hpp"
#include "optimize/search/design_optimizer.hpp"
#include "optimize/spec/optimization_spec.hpp"
#include "studies/optimization/optimization_report.hpp"

namespace fm = foldhand::model;
namespace fo = foldhand::optimize;
namespace fs = std::filesystem;

namespace {

const char* kL1 = "fingers[index].phalanges[0].length_mm";
const char* kL2 = "fingers[index].phalanges[1].length_mm";

std::string spec_text(int ge, int le, const std::string& extra_sampling = "",
                      bool normalise = true) {
  return std::string("variables:\n") + "  - {path: \"" + kL1 + "\", min: 35, max: 55}\n" +
         "  - {path: \"" + kL2 + "\", min: 25, max: 45}\n" +
         "objective:\n  - {metric: eta, config: [1, 2], palm: adducted}\n" +
         "normalise: " + (normalise ? "true" : "false") + "\n" +
         "constraints:\n  spring_stress: fingers\n" +
         "algorithm:\n  global: GN_ISRES\n  local: LN_COBYLA\n  global_evaluations: " +
         std::to_string(ge) + "\n  local_evaluations: " + std::to_string(le) +
         "\nsampling:\n  seed: 7\n  replicates: 2\n" + extra_sampling +
         "sensitivity:\n  enabled: false\n";
}

// A smooth metric with its peak at (50, 30) mm plus a small seed-dependent offset (a sampling
// error): a real gain, measured exactly on any set.
fo::MetricFunction smooth(std::atomic<int>* calls = nullptr) {
  return [calls](const fm::Hand& h, uint64_t seed) {
    if (calls) ++*calls;
    const double l1 = fm::get_hand_parameter(h, kL1), l2 = fm::get_hand_parameter(h, kL2);
    const double noise = 1e-3 * static_cast<double>(fm::splitmix64(seed) % 1000) / 1000;
    return std::vector<double>{std::exp(-((l1 - 50) * (l1 - 50) + (l2 - 30) * (l2 - 30)) / 100) +
                               noise};
  };
}

uint64_t bits(double v) {
  uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// Pure noise: a uniform value in [1, 2) hashed from the design and the seed, so designs differ
// only by how a point set treats them — the objective has nothing to find.
fo::MetricFunction noise_only() {
  return [](const fm::Hand& h, uint64_t seed) {
    const uint64_t k = fm::splitmix64(fm::splitmix64(bits(fm::get_hand_parameter(h, kL1)) ^ seed) ^
                                      bits(fm::get_hand_parameter(h, kL2)));
    return std::vector<double>{1.0 + static_cast<double>(k >> 11) * 0x1.0p-53};
  };
}

fo::OptimizationResult run(const std::string& text, const fo::MetricFunction& f,
                           fo::OptimizeOptions opt = {}) {
  const fm::Hand h = fm::default_hand();
  const auto spec = fo::parse_optimization_spec(text, "spec.yaml", h);
  opt.progress = false;
  return fo::run_optimization(h, spec, f, opt);
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double sd(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

std::string tmp(const std::string& name) {
  return (fs::temp_directory_path() / ("foldhand_holdout_" + std::to_string(getpid()) + "_" + name))
      .string();
}

TEST(Holdout, SeedsAreDerivedRecordedAndDisjointFromTheRunsSeeds) {
  fo::SamplingSpec s;
  for (uint64_t seed : {uint64_t{0}, uint64_t{1}, uint64_t{7}, uint64_t{12345},
                        std::numeric_limits<uint64_t>::max() - 1}) {
    for (int replicates : {0, 4, 100}) {
      s.seed = seed;
      s.replicates = replicates;
      s.holdout_factor = 8;
      const uint64_t h = fo::holdout_seed(s);
      EXPECT_EQ(h, fo::holdout_seed(s));  // a function of the spec: recorded, reproducible
      for (uint64_t j = 0; j < 8; ++j)
        for (uint64_t r = 0; r <= static_cast<uint64_t>(replicates); ++r)
          EXPECT_NE(h + j, seed + r) << seed << " " << replicates;
    }
  }
  s.seed = 1;
  const uint64_t a = fo::holdout_seed(s);
  s.seed = 2;
  EXPECT_NE(a, fo::holdout_seed(s));
}

TEST(Holdout, StartAndOptimumAreReevaluatedOnTheHoldoutSetsWithTextbookStatistics) {
  const std::string text = spec_text(20, 30, "  holdout_factor: 5\n");
  const auto r = run(text, smooth());
  const auto& h = r.holdout;
  ASSERT_TRUE(h.error.empty()) << h.error;
  const auto spec = fo::parse_optimization_spec(text, "spec.yaml", fm::default_hand());
  EXPECT_EQ(h.seed, fo::holdout_seed(spec.sampling));
  ASSERT_EQ(h.seeds.size(), 5u);
  for (size_t j = 0; j < h.seeds.size(); ++j) EXPECT_EQ(h.seeds[j], h.seed + j);
  EXPECT_EQ(h.samples_per_set, spec.sampling.samples);
  EXPECT_EQ(h.samples, 5 * spec.sampling.samples);  // ≥ 4× the search's samples

  // The values: the metric at the recorded seeds, normalised by the start's in-sample value.
  const auto f = smooth();
  std::vector<double> vs, vb;
  for (uint64_t seed : h.seeds) {
    vs.push_back(f(fm::default_hand(), seed)[0] / r.reference[0]);  // the start is the default
    vb.push_back(f(r.best_hand, seed)[0] / r.reference[0]);
  }
  ASSERT_EQ(h.start_objective.size(), 5u);
  ASSERT_EQ(h.best_objective.size(), 5u);
  for (size_t j = 0; j < 5; ++j) {
    EXPECT_DOUBLE_EQ(h.start_objective[j], vs[j]) << j;
    EXPECT_DOUBLE_EQ(h.best_objective[j], vb[j]) << j;
  }
  std::vector<double> diff;
  for (size_t j = 0; j < 5; ++j) diff.push_back(vb[j] - vs[j]);
  EXPECT_NEAR(h.objective.start_mean, mean(vs), 1e-12);
  EXPECT_NEAR(h.objective.best_mean, mean(vb), 1e-12);
  EXPECT_NEAR(h.objective.start_se, sd(vs) / std::sqrt(5.0), 1e-12);
  EXPECT_NEAR(h.objective.best_se, sd(vb) / std::sqrt(5.0), 1e-12);
  EXPECT_NEAR(h.objective.gain, mean(vb) - mean(vs), 1e-12);
  EXPECT_NEAR(h.objective.gain_se, std::sqrt(sd(vs) * sd(vs) / 5 + sd(vb) * sd(vb) / 5), 1e-12);
  EXPECT_NEAR(h.objective.gain_se_paired, sd(diff) / std::sqrt(5.0), 1e-12);
  EXPECT_NEAR(h.objective.one_set_sd, sd(diff), 1e-12);
  EXPECT_DOUBLE_EQ(h.objective.in_sample_gain, r.best.objective - r.start.objective);
  ASSERT_EQ(h.metrics.size(), 1u);
  EXPECT_NEAR(h.metrics[0].gain, h.objective.gain * r.reference[0], 1e-12);
  // A real gain, with a sampling error 1000× smaller: it holds.
  EXPECT_GT(h.objective.gain, 0.5);
  EXPECT_TRUE(h.holds);
  // They are journalled evaluations of the start's and the optimum's designs.
  int holdouts = 0;
  for (const auto& e : r.history)
    if (e.phase == "holdout") {
      ++holdouts;
      EXPECT_TRUE(e.x == r.x_start || e.x == r.x_best);
    }
  EXPECT_EQ(holdouts, 10);
}

TEST(Holdout, AGainFoundInNoiseDoesNotHoldOutOfSample) {
  // Nothing to find: the search's best design is the one its point set happens to favour.
  const auto r = run(spec_text(40, 20, "  holdout_factor: 16\n", false), noise_only());
  const auto& h = r.holdout;
  ASSERT_TRUE(h.error.empty()) << h.error;
  EXPECT_GT(r.best.objective, r.start.objective);  // an in-sample "gain" …
  EXPECT_FALSE(h.holds) << h.objective.gain << " ± " << h.objective.gain_se;  // … that vanishes
  EXPECT_LT(std::fabs(h.objective.gain), 4 * h.objective.gain_se);
  // Uniform noise of width 1: a one-set gain has sd √(2/12).
  EXPECT_NEAR(h.objective.one_set_sd, std::sqrt(2.0 / 12), 0.15);
}

TEST(Holdout, ARunStoppedInTheHoldoutResumesToTheSameResultBytes) {
  const std::string text = spec_text(20, 20);
  const auto spec = fo::parse_optimization_spec(text, "spec.yaml", fm::default_hand());
  const std::string j_full = tmp("full.jsonl"), j_cut = tmp("cut.jsonl");
  fs::remove(j_full);
  fs::remove(j_cut);
  // A clock that never moves: durations are 0, so the results compare byte for byte.
  const auto frozen = [] { return 0.0; };
  fo::OptimizeOptions o;
  o.journal_path = j_full;
  o.clock = frozen;
  const auto full = run(text, smooth(), o);
  int first_holdout = -1;
  for (const auto& e : full.history)
    if (e.phase == "holdout" && first_holdout < 0) first_holdout = e.index;
  ASSERT_GT(first_holdout, 0);

  // Stopped after the third hold-out evaluation (the start's probe is one call more) …
  std::atomic<bool> stop{false};
  std::atomic<int> calls{0};
  const auto f = smooth(&calls);
  const auto stopping = [&](const fm::Hand& h, uint64_t seed) {
    auto v = f(h, seed);
    if (calls.load() >= first_holdout + 1 + 3) stop.store(true);
    return v;
  };
  fo::OptimizeOptions oc;
  oc.journal_path = j_cut;
  oc.stop_flag = &stop;
  oc.clock = frozen;
  const auto cut = run(text, stopping, oc);
  ASSERT_TRUE(cut.stopped);
  EXPECT_EQ(cut.history.back().phase, "holdout");
  EXPECT_LT(cut.evaluations, full.evaluations);

  // … and resumed: the same result, to the byte, but for the count of replayed evaluations.
  fo::OptimizeOptions orr;
  orr.journal_path = j_cut;
  orr.resume = true;
  orr.clock = frozen;
  const auto resumed = run(text, smooth(), orr);
  ASSERT_FALSE(resumed.stopped);
  EXPECT_EQ(resumed.replayed, cut.evaluations);
  auto json = [&](const fo::OptimizationResult& x) {
    auto j = nlohmann::json::parse(
        foldhand::studies::optimization_result_json(spec, "<default>", "sha", x, {}));
    j.erase("replayed_from_journal");
    return j.dump();
  };
  EXPECT_EQ(json(resumed), json(full));
  EXPECT_EQ(resumed.holdout.start_objective, full.holdout.start_objective);
  EXPECT_EQ(resumed.holdout.best_objective, full.holdout.best_objective);
  fs::remove(j_full);
  fs::remove(j_cut);
}

TEST(Holdout, ASpecAsksForAtLeastFourSets) {
  EXPECT_THROW(fo::parse_optimization_spec(spec_text(5, 5, "  holdout_factor: 3\n"), "spec.yaml",
                                           fm::default_hand()),
               foldhand::InputError);
}

// The shipped example, its own budget and sampling (no replicates, sensitivities or sizing, which
// do not change the optimum): the optimum beats the start on the hold-out sets by more than 2
// combined SE, and the in-sample gain is not more than 3 one-set sds above the hold-out gain (what
// the search's selection on one point set could add by chance).
//
// The example samples 65536 postures per evaluation because at 16384 it did not pass (the finding
// in optimize/README.md "Out of sample"): about 22 grasp instances for Ω = (1,2,3) folding, an sd
// of 0.25–0.5 (of 3) per evaluation that designs barely share, so the half-budget search picked
// the design its point set favoured (+0.47 in sample → −0.12 ± 0.14 out). At 65536 the shipped
// budget measured +0.63 → +0.71 ± 0.065 (tree of 17 Dec 15:31).
TEST(Holdout, TheGainOfTheFingers123ExampleHoldsOutOfSample) {
  const fm::Hand hand = fm::default_hand();
  const std::string path = std::string(FOLDHAND_SOURCE_DIR) + "/examples/optimize/fingers_123.yaml";
  fo::OptimizationSpec spec =
      fo::parse_optimization_spec(foldhand::io::read_file(path), path, hand);
  ASSERT_EQ(spec.sampling.samples, 65536u);
  ASSERT_EQ(spec.sampling.holdout_factor, 4);
  spec.sampling.replicates = 0;
  spec.sensitivity.enabled = false;
  fo::OptimizeOptions o;
  o.progress = false;
  const auto r = fo::run_optimization(hand, spec, fo::grasp_metric_function(hand, spec), o);
  const auto& h = r.holdout;
  ASSERT_TRUE(h.error.empty()) << h.error;
  std::cout << foldhand::studies::holdout_summary_text(spec, r);
  EXPECT_EQ(h.samples, 4 * 65536u);
  EXPECT_GT(h.objective.gain, 2 * h.objective.gain_se) << "the gain does not hold out of sample";
  EXPECT_TRUE(h.holds);
  EXPECT_LE(h.objective.in_sample_gain - h.objective.gain, 3 * h.objective.one_set_sd)
      << "the in-sample gain is far above the hold-out gain: the search fits its point set";
}

}  // namespace
