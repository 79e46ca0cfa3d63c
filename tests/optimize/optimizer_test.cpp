// The optimiser's plumbing (spec → hand-file paths → constraints → NLopt → journal → result) on
// problems with known optima, resume, and the real grasp objective on a tiny budget.
//
// Known optimum: the metric is an analytic function of the index finger's two phalanx lengths,
//   m = exp(−((L1 − 50)² + (L2 − 30)²) / 100)        (lengths in mm)
// maximised over L1 ∈ [35, 55], L2 ∈ [25, 45] under the relation L1 ≤ L2 + 10. The unconstrained
// peak (50, 30) violates it, so the optimum lies on L1 = L2 + 10: minimising
// (L2 − 40)² + (L2 − 30)² gives L2 = 35, L1 = 45, m = e^(−0.5).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "model/hand/default_hand.hpp"
#include "model/hand/hand_parameter.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/io/input_error.hpp"
#include "optimize/constraints/design_constraints.hpp"
#include "optimize/search/design_optimizer.hpp"
#include "optimize/spec/optimization_spec.hpp"
#include "studies/optimization/optimization_report.hpp"

namespace fm = foldhand::model;
namespace fo = foldhand::optimize;
namespace fs = std::filesystem;

namespace {

const char* kL1 = "fingers[index].phalanges[0].length_mm";
const char* kL2 = "fingers[index].phalanges[1].length_mm";

std::string spec_text(const std::string& global, const std::string& local, int ge, int le,
                      bool relation = true) {
  std::string s = std::string("variables:\n") + "  - {path: \"" + kL1 + "\", min: 35, max: 55}\n" +
                  "  - {path: \"" + kL2 + "\", min: 25, max: 45}\n" +
                  "objective:\n  - {metric: eta, config: [1, 2], palm: adducted}\n" +
                  "constraints:\n  spring_stress: fingers\n";
  if (relation)
    s += std::string("  relations:\n    - {left: \"") + kL1 + "\", right: \"" + kL2 +
         "\", offset: 10}\n";
  s += "algorithm:\n  global: " + global + "\n  local: " + local +
       "\n  global_evaluations: " + std::to_string(ge) +
       "\n  local_evaluations: " + std::to_string(le) +
       "\nsampling:\n  replicates: 2\nsensitivity:\n  step_fraction: 0.05\n";
  return s;
}

fo::MetricFunction analytic(std::atomic<int>* calls = nullptr) {
  return [calls](const fm::Hand& h, uint64_t seed) {
    if (calls) ++*calls;
    const double l1 = fm::get_hand_parameter(h, kL1), l2 = fm::get_hand_parameter(h, kL2);
    // The seed shifts the value slightly, like a sampling error, so replicates have a spread.
    const double noise = 1e-3 * static_cast<double>(seed % 3);
    return std::vector<double>{std::exp(-((l1 - 50) * (l1 - 50) + (l2 - 30) * (l2 - 30)) / 100) +
                               noise};
  };
}

fo::OptimizationResult run(const std::string& text, const fo::MetricFunction& f,
                           fo::OptimizeOptions opt = {}) {
  const fm::Hand h = fm::default_hand();
  const auto spec = fo::parse_optimization_spec(text, "spec.yaml", h);
  opt.progress = false;
  return fo::run_optimization(h, spec, f, opt);
}

std::string tmp(const std::string& name) {
  return (fs::temp_directory_path() / ("foldhand_opt_" + std::to_string(getpid()) + "_" + name))
      .string();
}

TEST(Optimizer, CobylaFindsTheConstrainedOptimumAndTheConstraintHolds) {
  const auto r = run(spec_text("none", "LN_COBYLA", 0, 200), analytic());
  EXPECT_NEAR(r.x_best[0], 45.0, 0.3);
  EXPECT_NEAR(r.x_best[1], 35.0, 0.3);
  EXPECT_TRUE(fo::feasible(r.best.constraints));
  // The relation as the user wrote it, on the returned hand itself.
  EXPECT_LE(fm::get_hand_parameter(r.best_hand, kL1),
            fm::get_hand_parameter(r.best_hand, kL2) + 10 + 1e-9);
  // Normalised by the start: m(46, 42) = exp(−1.6).
  EXPECT_NEAR(r.best.objective, std::exp(-0.5) / std::exp(-1.6), 0.01);
}

TEST(Optimizer, UnconstrainedBobyqaReachesThePeak) {
  const auto r = run(spec_text("none", "LN_BOBYQA", 0, 200, false), analytic());
  EXPECT_NEAR(r.x_best[0], 50.0, 0.2);
  EXPECT_NEAR(r.x_best[1], 30.0, 0.2);
}

// Every global method, then a local one, runs through the same plumbing, returns a feasible design
// at least as good as the start, and (with the local pass) gets near the constrained optimum.
TEST(Optimizer, EveryGlobalMethodReturnsAFeasibleImprovement) {
  for (const std::string g : {"GN_ISRES", "GN_CRS2_LM", "GN_DIRECT_L", "GN_MLSL_LDS"}) {
    SCOPED_TRACE(g);
    const auto r = run(spec_text(g, "LN_COBYLA", 80, 120), analytic());
    EXPECT_TRUE(fo::feasible(r.best.constraints));
    EXPECT_GE(r.best.objective, r.start.objective);
    EXPECT_LE(fm::get_hand_parameter(r.best_hand, kL1),
              fm::get_hand_parameter(r.best_hand, kL2) + 10 + 1e-9);
    EXPECT_NEAR(r.best.objective, std::exp(-0.5) / std::exp(-1.6), 0.05);
  }
}

TEST(Optimizer, ReplicatesAndSensitivitiesAreReported) {
  const auto r = run(spec_text("none", "LN_COBYLA", 0, 200), analytic());
  ASSERT_EQ(r.best_replicates.objective.size(), 3u);  // fixed seed + 2
  EXPECT_GT(r.best_replicates.sd, 0);
  ASSERT_EQ(r.sensitivities.size(), 2u);
  // At the constrained optimum the objective rises along +L1 … but that step is infeasible.
  EXPECT_FALSE(r.sensitivities[0].feasible_plus);
  EXPECT_TRUE(r.sensitivities[0].feasible_minus);
  // Analytic: ∂f/∂L2 at (45, 35) = −2(35 − 30)/100 · e^(−0.5)/e^(−1.6) ≈ −0.30 per mm.
  EXPECT_NEAR(r.sensitivities[1].derivative, -0.1 * std::exp(1.1), 0.02);
}

TEST(Optimizer, StoppedRunResumesToTheIdenticalResult) {
  const std::string text = spec_text("GN_ISRES", "LN_COBYLA", 40, 40);
  const std::string j_full = tmp("full.jsonl"), j_cut = tmp("cut.jsonl");
  fs::remove(j_full);
  fs::remove(j_cut);
  fo::OptimizeOptions o;
  o.journal_path = j_full;
  const auto full = run(text, analytic(), o);

  // The same run stopped after 23 fresh evaluations (the stop flag, as SIGINT sets it) …
  std::atomic<bool> stop{false};
  std::atomic<int> calls{0};
  auto f = analytic(&calls);
  auto stopping = [&](const fm::Hand& h, uint64_t seed) {
    auto v = f(h, seed);
    if (calls.load() >= 23) stop.store(true);
    return v;
  };
  fo::OptimizeOptions oc;
  oc.journal_path = j_cut;
  oc.stop_flag = &stop;
  const auto cut = run(text, stopping, oc);
  EXPECT_TRUE(cut.stopped);
  EXPECT_LT(cut.evaluations, full.evaluations);

  // … and resumed in a fresh run: the journal answers the first part, the rest is computed.
  std::atomic<int> resumed_calls{0};
  fo::OptimizeOptions orr;
  orr.journal_path = j_cut;
  orr.resume = true;
  const auto resumed = run(text, analytic(&resumed_calls), orr);
  EXPECT_FALSE(resumed.stopped);
  EXPECT_EQ(resumed.replayed, cut.evaluations);
  EXPECT_EQ(resumed.x_best, full.x_best);
  EXPECT_EQ(resumed.best.objective, full.best.objective);
  ASSERT_EQ(resumed.history.size(), full.history.size());
  for (size_t k = 0; k < full.history.size(); ++k) {
    EXPECT_EQ(resumed.history[k].x, full.history[k].x) << k;
    EXPECT_EQ(resumed.history[k].objective, full.history[k].objective) << k;
  }
  // Only the designs after the stop were evaluated again (the start's probe is one call more).
  EXPECT_LE(resumed_calls.load(), full.evaluations - cut.evaluations + 1);
  fs::remove(j_full);
  fs::remove(j_cut);
}

TEST(Optimizer, JournalOfAnotherSpecIsRefused) {
  const std::string j = tmp("other.jsonl");
  fs::remove(j);
  fo::OptimizeOptions o;
  o.journal_path = j;
  run(spec_text("none", "LN_COBYLA", 0, 10), analytic(), o);
  o.resume = true;
  EXPECT_THROW(run(spec_text("none", "LN_COBYLA", 0, 11), analytic(), o), foldhand::InputError);
  o.resume = false;  // an existing journal without --resume
  EXPECT_THROW(run(spec_text("none", "LN_COBYLA", 0, 10), analytic(), o), foldhand::InputError);
  fs::remove(j);
}

// The real objective (η and MSSV by the grasp analysis) on a tiny budget: the optimised design's
// objective is at least the start's on the same point set, and re-evaluating it gives the same.
TEST(Optimizer, GraspObjectiveNeverWorseThanTheStartOnTheSamePointSet) {
  const std::string text = std::string("variables:\n") + "  - {path: \"" + kL1 +
                           "\", min: 40, max: 52}\n" + "  - {path: \"" + kL2 +
                           "\", min: 36, max: 46}\n" +
                           "objective:\n  - {metric: eta, config: [1, 2, 3], palm: adducted}\n"
                           "  - {metric: mssv, config: [1, 2, 3], palm: adducted}\n"
                           "constraints:\n  spring_stress: fingers\n"
                           "algorithm:\n  global: GN_DIRECT_L\n  local: none\n"
                           "  global_evaluations: 6\n"
                           "sampling:\n  samples: 2048\n  replicates: 1\n"
                           "sensitivity:\n  enabled: false\n";
  const fm::Hand h = fm::default_hand();
  const auto spec = fo::parse_optimization_spec(text, "spec.yaml", h);
  const auto f = fo::grasp_metric_function(h, spec);
  fo::OptimizeOptions o;
  o.progress = false;
  const auto r = fo::run_optimization(h, spec, f, o);
  EXPECT_NEAR(r.start.objective, 2.0, 1e-12);  // two terms, each 1 at the start
  EXPECT_GE(r.best.objective, r.start.objective);
  const auto again = f(r.best_hand, spec.sampling.seed);
  EXPECT_EQ(again, r.best.metrics);
}

// The wall-time budget on an injected clock (never the machine's speed): every metric evaluation
// advances it by 1/8 s (exact in binary), the budget is 1 s and it is checked before each global or
// local evaluation, so the search stops after exactly nine evaluations (the start and eight
// global ones: 8/8 s is not over budget, 9/8 s is). GN_ISRES handles the constraints natively, so
// every evaluation calls the metric. Replicates and sensitivities still run after the budget.
TEST(Optimizer, WallTimeBudgetStopsTheSearchWithAFeasibleResult) {
  std::string text = spec_text("GN_ISRES", "LN_COBYLA", 100000, 100000);
  text.replace(text.find("algorithm:\n"), 11, "algorithm:\n  max_wall_s: 1.0\n");
  std::atomic<int> calls{0};
  fo::OptimizeOptions o;
  o.clock = [&calls] { return 0.125 * calls.load(); };
  const auto r = run(text, analytic(&calls), o);
  EXPECT_EQ(r.stop_reason, "wall-time budget");
  EXPECT_FALSE(r.stopped);  // a budget is a normal end: replicates and sensitivities still run
  int search = 0;
  for (const auto& e : r.history)
    search += e.phase == "start" || e.phase == "global" || e.phase == "local";
  EXPECT_EQ(search, 9);
  EXPECT_TRUE(fo::feasible(r.best.constraints));
  EXPECT_GE(r.best.objective, r.start.objective);
  EXPECT_EQ(r.sensitivities.size(), 2u);
  // The run's times are the injected clock's: one metric call per evaluation, 1/8 s each.
  EXPECT_EQ(r.wall_s, 0.125 * calls.load());
  EXPECT_EQ(calls.load(), r.evaluations);
  for (const auto& e : r.history) EXPECT_EQ(e.seconds, 0.125) << e.phase << " " << e.index;

  // The same search on a clock that never advances is not stopped by the budget.
  std::string small = spec_text("GN_ISRES", "LN_COBYLA", 40, 30);
  small.replace(small.find("algorithm:\n"), 11, "algorithm:\n  max_wall_s: 1.0\n");
  fo::OptimizeOptions frozen;
  frozen.clock = [] { return 42.0; };
  const auto f = run(small, analytic(), frozen);
  EXPECT_EQ(f.stop_reason, "completed");
  EXPECT_EQ(f.wall_s, 0.0);
}

// An optimised base-spring rate is handed to the spring tuner, which names a standard spring
// within the start spring's space (OD 5 mm, ≤ 6 coils) at that rate.
TEST(Optimizer, OptimisedSpringRateGetsARealSpring) {
  const char* rate = "fingers[index].base.spring.rate_nmm_per_rad";
  const std::string text = std::string("variables:\n  - {path: \"") + rate +
                           "\", min: 3, max: 12}\n" +
                           "objective:\n  - {metric: eta, config: [1, 2], palm: adducted}\n" +
                           "constraints:\n  spring_stress: fingers\n" +
                           "algorithm:\n  global: none\n  local: LN_COBYLA\n"
                           "  local_evaluations: 40\nsampling:\n  replicates: 0\n";
  const fm::Hand h = fm::default_hand();
  const auto spec = fo::parse_optimization_spec(text, "spec.yaml", h);
  // Peak at 9 N·mm/rad.
  const fo::MetricFunction f = [rate](const fm::Hand& hand, uint64_t) {
    const double k = fm::get_hand_parameter(hand, rate);
    return std::vector<double>{1.0 / (1.0 + (k - 9) * (k - 9))};
  };
  fo::OptimizeOptions o;
  o.progress = false;
  const auto r = fo::run_optimization(h, spec, f, o);
  EXPECT_NEAR(r.x_best[0], 9.0, 0.05);
  const auto springs = foldhand::studies::suggest_springs(h, spec, r);
  ASSERT_EQ(springs.size(), 1u);
  EXPECT_FALSE(springs[0].spring.empty()) << springs[0].note;
  EXPECT_LT(std::fabs(springs[0].rate_error), 0.05);  // within 5 % of the optimised rate
  EXPECT_GE(springs[0].stress_margin, 0.0);
}

// ---- bad specs ----
void expect_spec_error(const std::string& text, const std::string& key, int line,
                       const std::string& fragment = "") {
  const fm::Hand h = fm::default_hand();
  try {
    const auto spec = fo::parse_optimization_spec(text, "spec.yaml", h);
    fo::OptimizeOptions o;
    o.progress = false;
    fo::run_optimization(h, spec, analytic(), o);
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const foldhand::InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("spec.yaml"), std::string::npos) << msg;
    if (!key.empty()) {
      EXPECT_NE(msg.find("'" + key), std::string::npos) << msg;
    }
    if (line > 0) {
      EXPECT_NE(msg.find("spec.yaml:" + std::to_string(line)), std::string::npos) << msg;
    }
    if (!fragment.empty()) {
      EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
    }
  }
}

TEST(OptimizerSpec, BadSpecsAreRefusedWithTheKeyNamed) {
  const std::string obj = "objective:\n  - {metric: eta, config: [1, 2], palm: adducted}\n";
  expect_spec_error(
      "variables:\n  - {path: \"fingers[index].phalanges[0].lenght_mm\", min: 35, "
      "max: 55}\n" +
          obj,
      "fingers[index].phalanges[0].lenght_mm", 2, "valid keys there");
  expect_spec_error(
      "variables:\n  - {path: \"fingers[pinky].phalanges[0].length_mm\", min: 35, "
      "max: 55}\n" +
          obj,
      "fingers[pinky]", 2, "no element 'pinky'");
  expect_spec_error(
      std::string("variables:\n  - {path: \"") + kL1 + "\", min: 50, max: 50}\n" + obj,
      "variables[0].max", 2, "empty bounds");
  expect_spec_error(
      std::string("variables:\n  - {path: \"") + kL1 + "\", min: 50, max: 55}\n" + obj,
      "variables[0]", 2, "outside [min, max]");
  expect_spec_error(std::string("variables:\n  - {path: \"") + kL1 + "\", min: 35, max: 55}\n" +
                        obj + "algorithm:\n  global: GN_MAGIC\n",
                    "algorithm.global", 6, "GN_MAGIC");
  expect_spec_error(std::string("variables:\n  - {path: \"") + kL1 + "\", min: 35, max: 55}\n" +
                        obj + "constraints:\n  envelop: true\n",
                    "constraints.envelop", 6, "unknown key");
  expect_spec_error(std::string("variables:\n  - {path: \"") + kL1 + "\", min: 35, max: 55}\n" +
                        "objective:\n  - {metric: eta, config: [2, 3]}\n",
                    "objective[0].config", 4, "");
  expect_spec_error(std::string("variables:\n  - {path: \"") + kL1 + "\", min: 35, max: 55}\n",
                    "objective", 0, "missing");
  // In-hand metrics are sweep metrics (a grasp held or lost), not objectives.
  expect_spec_error(std::string("variables:\n  - {path: \"") + kL1 + "\", min: 35, max: 55}\n" +
                        "objective:\n  - {metric: inhand_travel, diameter_mm: 65, mass_g: 11}\n",
                    "objective[0].metric", 4, "use them in a sweep");
  // Infeasible start: the default palm springs exceed the allowable stress when the palm is
  // closed (README, model section), so checking every spring refuses the start, naming it.
  expect_spec_error(std::string("variables:\n  - {path: \"") + kL1 + "\", min: 35, max: 55}\n" +
                        obj + "constraints:\n  spring_stress: all\n",
                    "constraints", 0, "spring_stress[palm.springs[0]]");
}

}  // namespace
