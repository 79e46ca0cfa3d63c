// NLopt global + local search with a journal, replicates and sensitivities (see
// design_optimizer.hpp).
#include "optimize/search/design_optimizer.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>

#include "model/hand/hand_parameter.hpp"
#include "model/io/input_error.hpp"
#include "model/io/version.hpp"
#include "model/palm/palm_table.hpp"
#include "model/sampling/unit_cube_sampler.hpp"

namespace foldhand::optimize {
namespace {

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct StopSearch {
  std::string reason;
};

bool native_constraints(const std::string& algorithm) {
  return algorithm == "GN_ISRES" || algorithm == "LN_COBYLA";
}

nlopt::algorithm nlopt_algorithm(const std::string& name) {
  if (name == "GN_ISRES") return nlopt::GN_ISRES;
  if (name == "GN_CRS2_LM") return nlopt::GN_CRS2_LM;
  if (name == "GN_DIRECT_L") return nlopt::GN_DIRECT_L;
  if (name == "GN_MLSL_LDS") return nlopt::GN_MLSL_LDS;
  if (name == "LN_BOBYQA") return nlopt::LN_BOBYQA;
  return nlopt::LN_COBYLA;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

double sample_sd(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

// Mean, standard error and paired statistics of a metric at the start and the optimum over the
// hold-out sets (HoldoutTerm).
HoldoutTerm holdout_term(const std::vector<double>& start, const std::vector<double>& best,
                         double in_sample_gain) {
  HoldoutTerm t;
  const double root_n = std::sqrt(static_cast<double>(start.size()));
  std::vector<double> diff(start.size());
  for (size_t j = 0; j < start.size(); ++j) diff[j] = best[j] - start[j];
  t.start_mean = mean(start);
  t.best_mean = mean(best);
  t.start_se = sample_sd(start) / root_n;
  t.best_se = sample_sd(best) / root_n;
  t.gain = t.best_mean - t.start_mean;
  t.gain_se = std::hypot(t.start_se, t.best_se);
  t.one_set_sd = sample_sd(diff);
  t.gain_se_paired = t.one_set_sd / root_n;
  t.in_sample_gain = in_sample_gain;
  return t;
}

bool variables_move_palm(const OptimizationSpec& spec) {
  for (const auto& v : spec.variables)
    if (model::parameter_moves_palm(v.path)) return true;
  return false;
}

// The design at x: the variables written into `base` through its hand file.
model::Hand design_hand(const model::Hand& base, const OptimizationSpec& spec,
                        const std::vector<double>& x) {
  std::vector<model::HandParameterValue> values;
  for (size_t i = 0; i < x.size(); ++i) values.push_back({spec.variables[i].path, x[i]});
  return model::set_hand_parameters(base, values, spec.source, spec.variables[0].line);
}

// The state of one run: evaluation (with journal replay), best tracking, progress.
class Run {
 public:
  Run(const model::Hand& start, const OptimizationSpec& spec, const MetricFunction& metrics,
      const OptimizeOptions& opt)
      : start_(start), spec_(spec), metrics_(metrics), opt_(opt), t0_(now()) {
    fingers_ = objective_fingers(spec);
    if (!variables_move_palm(spec)) palm_values_ = palm_constraints(start, spec.constraints);
    if (!opt.journal_path.empty()) {
      journal_.emplace(opt.journal_path, JournalHeader{spec.text_sha256, opt.hand_sha256, kVersion},
                       opt.resume);
    }
    planned_ = 1 + spec.algorithm.global_evaluations * (spec.algorithm.global != "none") +
               spec.algorithm.local_evaluations * (spec.algorithm.local != "none") +
               2 * spec.sampling.replicates + 2 * spec.sampling.holdout_factor +
               (spec.sensitivity.enabled ? 2 * static_cast<int>(spec.variables.size()) : 0);
  }

  std::vector<double> to_x(const std::vector<double>& u) const {
    std::vector<double> x(u.size());
    for (size_t i = 0; i < u.size(); ++i) {
      const auto& v = spec_.variables[i];
      x[i] = v.min + std::clamp(u[i], 0.0, 1.0) * (v.max - v.min);
    }
    return x;
  }
  std::vector<double> to_u(const std::vector<double>& x) const {
    std::vector<double> u(x.size());
    for (size_t i = 0; i < x.size(); ++i) {
      const auto& v = spec_.variables[i];
      u[i] = (x[i] - v.min) / (v.max - v.min);
    }
    return u;
  }

  model::Hand hand_at(const std::vector<double>& x) const { return design_hand(start_, spec_, x); }

  // The run's clock in seconds (OptimizeOptions::clock, or steady_clock).
  double now() const { return opt_.clock ? opt_.clock() : steady_seconds(); }

  // Computes one evaluation (no journal). `always_metrics`: evaluate metrics even when infeasible.
  Evaluation compute(const std::vector<double>& x, const std::string& phase, uint64_t seed,
                     bool native, bool always_metrics) const {
    const double t = now();
    Evaluation e;
    e.phase = phase;
    e.seed = seed;
    e.x = x;
    try {
      const model::Hand hand = hand_at(x);
      e.constraints = evaluate_constraints(hand, spec_.constraints, spec_.sampling.tendon_tension_n,
                                           fingers_, palm_values_ ? &*palm_values_ : nullptr);
      e.feasible = feasible(e.constraints);
      if (e.feasible || native || always_metrics) {
        e.metrics = metrics_(hand, seed);
        e.metrics_evaluated = true;
      }
    } catch (const std::exception& ex) {
      e.error = ex.what();
      e.feasible = false;
    }
    e.objective = score(e, native);
    e.seconds = now() - t;
    return e;
  }

  double weighted(const std::vector<double>& m) const {
    double f = 0;
    for (size_t k = 0; k < spec_.objective.size(); ++k)
      f += spec_.objective[k].weight * m[k] / reference_[k];
    return f;
  }

  double score(const Evaluation& e, bool native) const {
    if (!e.error.empty()) return -11.0;  // an invalid hand or a failed model: below everything
    double violation = 0;
    for (const auto& c : e.constraints) violation += std::max(0.0, c.g);
    if (e.metrics_evaluated && (e.feasible || native)) return weighted(e.metrics);
    if (e.metrics_evaluated) return weighted(e.metrics);  // sensitivity points
    return -1.0 - 10.0 * violation;
  }

  // The evaluation of x: from the journal when it has it, else computed and journalled.
  const Evaluation& evaluate(const std::vector<double>& x, const std::string& phase, uint64_t seed,
                             bool native, bool always_metrics = false) {
    const size_t k = history_.size();
    Evaluation e;
    if (journal_ && k < journal_->recorded().size()) {
      e = journal_->recorded()[k];
      if (e.x != x || e.phase != phase || e.seed != seed)
        throw InputError(opt_.journal_path, static_cast<int>(k) + 2, "",
                         "the journal diverges from this run at evaluation " + std::to_string(k) +
                             " (another spec, hand or foldhand version wrote it): refusing to mix");
      ++replayed_;
    } else {
      if (opt_.stop_flag && opt_.stop_flag->load()) throw StopSearch{"stopped"};
      if (spec_.algorithm.max_wall_s > 0 && now() - t0_ > spec_.algorithm.max_wall_s &&
          (phase == "global" || phase == "local"))
        throw StopSearch{"wall-time budget"};
      if (k == 0 && start_probe_ && phase == "start" && x == start_probe_->x) {
        // The start was computed to set the normalisation; score it now that it is set.
        e = *start_probe_;
        e.objective = score(e, native);
      } else {
        e = compute(x, phase, seed, native, always_metrics);
      }
      e.index = static_cast<int>(k);
      if (journal_) journal_->append(e);
      fresh_seconds_ += e.seconds;
      ++fresh_;
    }
    e.index = static_cast<int>(k);
    history_.push_back(e);
    if ((phase == "start" || phase == "global" || phase == "local") && e.feasible &&
        e.metrics_evaluated && (best_ < 0 || e.objective > history_[best_].objective))
      best_ = static_cast<int>(k);
    if (opt_.progress) progress(history_.back());
    return history_.back();
  }

  void progress(const Evaluation& e) const {
    const double elapsed = now() - t0_;
    const int left = std::max(0, planned_ - static_cast<int>(history_.size()));
    const double per = fresh_ > 0 ? fresh_seconds_ / fresh_ : 0;
    double eta = left * per;
    if (spec_.algorithm.max_wall_s > 0)
      eta = std::min(eta, std::max(0.0, spec_.algorithm.max_wall_s - elapsed));
    std::fprintf(stderr, "optimize: %4zu [%s] f=%.5g%s best=%.5g  %.1f s, ~%.0f s left%s\n",
                 history_.size(), e.phase.c_str(), e.objective,
                 e.feasible ? "" : (e.error.empty() ? " (infeasible)" : " (invalid)"),
                 best_ >= 0 ? history_[best_].objective : 0.0, elapsed, eta,
                 replayed_ > 0 && e.index < replayed_ ? " (journal)" : "");
  }

  void set_reference(const std::vector<double>& m) {
    reference_.assign(spec_.objective.size(), 1.0);
    if (!spec_.normalise) return;
    for (size_t k = 0; k < m.size(); ++k) {
      if (!(m[k] > 0))
        throw InputError(spec_.source, 0, "objective[" + std::to_string(k) + "]",
                         metric_label(spec_.objective[k].metric) +
                             " is 0 at the start, so it cannot be normalised by its start value "
                             "(more samples, another configuration, or normalise: false)");
      reference_[k] = m[k];
    }
  }

  // One NLopt phase from u0; returns normally on budget/convergence/roundoff.
  void nlopt_phase(const std::string& algo_name, const std::string& phase, int budget,
                   std::vector<double> u0) {
    if (budget <= 0 || algo_name == "none") return;
    const size_t n = u0.size();
    const bool native = native_constraints(algo_name);
    nlopt::opt o(nlopt_algorithm(algo_name), static_cast<unsigned>(n));
    o.set_lower_bounds(std::vector<double>(n, 0.0));
    o.set_upper_bounds(std::vector<double>(n, 1.0));
    o.set_maxeval(budget);
    nlopt::srand(spec_.algorithm.seed);
    if (spec_.algorithm.population > 0 && phase == "global")
      o.set_population(static_cast<unsigned>(spec_.algorithm.population));
    std::unique_ptr<nlopt::opt> local;
    if (algo_name == "GN_MLSL_LDS") {
      local = std::make_unique<nlopt::opt>(nlopt_algorithm(spec_.algorithm.local),
                                           static_cast<unsigned>(n));
      local->set_xtol_rel(spec_.algorithm.local_xtol_rel);
      o.set_local_optimizer(*local);
    }
    if (phase == "local") {
      o.set_xtol_rel(spec_.algorithm.local_xtol_rel);
      o.set_initial_step(std::vector<double>(n, 0.1));
    }
    struct Ctx {
      Run* run;
      std::string phase;
      bool native;
      size_t constraint = 0;
    };
    Ctx ctx{this, phase, native};
    const auto objective = [](const std::vector<double>& u, std::vector<double>&, void* d) {
      auto* c = static_cast<Ctx*>(d);
      return c->run->evaluate_u(u, c->phase, c->native).objective;
    };
    o.set_max_objective(objective, &ctx);
    std::vector<Ctx> cctx;
    if (native) {
      cctx.reserve(constraint_names_.size());
      for (size_t j = 0; j < constraint_names_.size(); ++j) cctx.push_back({this, phase, true, j});
      for (auto& c : cctx) {
        o.add_inequality_constraint(
            [](const std::vector<double>& u, std::vector<double>&, void* d) {
              auto* cc = static_cast<Ctx*>(d);
              return cc->run->constraint_g(cc->run->evaluate_u(u, cc->phase, true), cc->constraint);
            },
            &c, 1e-9);
      }
    }
    double f = 0;
    try {
      o.optimize(u0, f);
    } catch (const nlopt::forced_stop&) {
    } catch (const nlopt::roundoff_limited&) {
    } catch (const std::runtime_error&) {
      // NLopt reports its own failures (e.g. a degenerate simplex) this way; the search ends.
    }
    if (pending_stop_) throw *pending_stop_;
  }

  const Evaluation& evaluate_u(const std::vector<double>& u, const std::string& phase,
                               bool native) {
    const std::vector<double> x = to_x(u);
    // NLopt asks for the objective and each constraint at the same point: answer from the last.
    if (!history_.empty() && history_.back().x == x && history_.back().phase == phase)
      return history_.back();
    try {
      return evaluate(x, phase, spec_.sampling.seed, native);
    } catch (const StopSearch& s) {
      pending_stop_ = s;
      throw nlopt::forced_stop();
    } catch (const InputError& e) {
      pending_error_ = std::make_shared<InputError>(e);
      pending_stop_ = StopSearch{"journal error"};
      throw nlopt::forced_stop();
    }
  }

  double constraint_g(const Evaluation& e, size_t j) const {
    if (!e.error.empty()) return 1.0;
    for (const auto& c : e.constraints)
      if (c.name == constraint_names_[j]) return c.g;
    return -1.0;  // not present in this design (e.g. a spring now given by its rate)
  }

  OptimizationResult run() {
    OptimizationResult r;
    const size_t n = spec_.variables.size();
    std::vector<double> x0(n);
    for (size_t i = 0; i < n; ++i)
      x0[i] = model::get_hand_parameter(start_, spec_.variables[i].path);
    r.x_start = x0;

    // The start: its metrics are the normalisation, so evaluate them before scoring.
    reference_.assign(spec_.objective.size(), 1.0);
    {
      Evaluation probe = compute(x0, "start", spec_.sampling.seed, true, true);
      if (!probe.error.empty())
        throw InputError(spec_.source, 0, "",
                         "the starting design cannot be evaluated: " + probe.error);
      if (!feasible(probe.constraints)) {
        std::string v;
        for (const auto& c : probe.constraints)
          if (!(c.g <= 1e-9))  // NaN counts as violated, as in feasible()
            v += "\n  " + c.name + ": " + std::to_string(c.value) + " > " +
                 std::to_string(c.limit) + " " + c.unit;
        throw InputError(spec_.source, 0, "constraints",
                         "the starting design is infeasible (a start must satisfy every "
                         "constraint):" +
                             v);
      }
      set_reference(probe.metrics);
      for (const auto& c : probe.constraints) constraint_names_.push_back(c.name);
      start_probe_ = std::move(probe);
    }
    try {
      r.start = evaluate(x0, "start", spec_.sampling.seed, true, true);
      std::vector<double> u = to_u(x0);
      nlopt_phase(spec_.algorithm.global, "global", spec_.algorithm.global_evaluations, u);
      if (spec_.algorithm.local != "none")
        nlopt_phase(spec_.algorithm.local, "local", spec_.algorithm.local_evaluations,
                    to_u(history_[best_].x));
      r.stop_reason = "completed";
    } catch (const StopSearch& s) {
      r.stop_reason = s.reason;
    }
    if (pending_error_) throw *pending_error_;
    r.stopped = r.stop_reason == "stopped";
    r.best = history_[best_];
    r.x_best = r.best.x;
    r.best_hand = hand_at(r.x_best);
    r.reference = reference_;
    if (!r.stopped) {
      try {
        r.start_replicates = replicates(r.start);
        r.best_replicates = best_ == 0 ? r.start_replicates : replicates(r.best);
        r.holdout = holdout(r.start, r.best);
        if (spec_.sensitivity.enabled) r.sensitivities = sensitivities(r.best);
      } catch (const StopSearch& s) {
        r.stop_reason = s.reason;
        r.stopped = true;
      }
    }
    r.history = history_;
    r.evaluations = static_cast<int>(history_.size());
    r.replayed = replayed_;
    r.wall_s = now() - t0_;
    return r;
  }

  ReplicateSummary replicates(const Evaluation& at) {
    ReplicateSummary s;
    std::vector<std::vector<double>> per_term(spec_.objective.size());
    auto add = [&](const Evaluation& e) {
      s.objective.push_back(e.objective);
      for (size_t k = 0; k < e.metrics.size(); ++k) per_term[k].push_back(e.metrics[k]);
    };
    add(at);
    for (int k = 1; k <= spec_.sampling.replicates; ++k)
      add(evaluate(at.x, "replicate", spec_.sampling.seed + static_cast<uint64_t>(k), true, true));
    s.mean = mean(s.objective);
    s.sd = sample_sd(s.objective);
    for (const auto& v : per_term) {
      s.metric_mean.push_back(mean(v));
      s.metric_sd.push_back(sample_sd(v));
    }
    return s;
  }

  // The start and the optimum on the hold-out sets (HoldoutSummary), start first, set by set.
  HoldoutSummary holdout(const Evaluation& start, const Evaluation& best) {
    HoldoutSummary h;
    h.seed = holdout_seed(spec_.sampling);
    const int sets = spec_.sampling.holdout_factor;
    h.samples_per_set = spec_.sampling.samples;
    h.samples = h.samples_per_set * static_cast<uint64_t>(sets);
    const size_t terms = spec_.objective.size();
    std::vector<std::vector<double>> ms(terms), mb(terms);
    // Copies, not references: evaluate() appends to the history a reference would point into.
    auto at = [&](const Evaluation& e, uint64_t seed) -> Evaluation {
      return evaluate(e.x, "holdout", seed, true, true);
    };
    for (const bool optimum : {false, true}) {
      if (optimum && best_ == 0) break;  // the start is the optimum: the same evaluations
      for (int j = 0; j < sets; ++j) {
        const uint64_t seed = h.seed + static_cast<uint64_t>(j);
        if (!optimum) h.seeds.push_back(seed);
        const Evaluation e = at(optimum ? best : start, seed);
        if (!e.error.empty() || !e.metrics_evaluated || e.metrics.size() != terms) {
          if (h.error.empty())
            h.error = std::string(optimum ? "the optimum" : "the start") + " at hold-out seed " +
                      std::to_string(seed) + ": " + (e.error.empty() ? "no metrics" : e.error);
          continue;
        }
        (optimum ? h.best_objective : h.start_objective).push_back(e.objective);
        for (size_t k = 0; k < terms; ++k) (optimum ? mb : ms)[k].push_back(e.metrics[k]);
      }
    }
    if (best_ == 0) {
      h.best_objective = h.start_objective;
      mb = ms;
    }
    if (!h.error.empty()) return h;
    h.objective =
        holdout_term(h.start_objective, h.best_objective, best.objective - start.objective);
    for (size_t k = 0; k < terms; ++k)
      h.metrics.push_back(holdout_term(ms[k], mb[k], best.metrics[k] - start.metrics[k]));
    h.holds = h.objective.gain > 2 * h.objective.gain_se;
    return h;
  }

  std::vector<Sensitivity> sensitivities(const Evaluation& at) {
    std::vector<Sensitivity> out;
    for (size_t i = 0; i < spec_.variables.size(); ++i) {
      const auto& v = spec_.variables[i];
      const double h = spec_.sensitivity.step_fraction * (v.max - v.min);
      Sensitivity s;
      s.path = v.path;
      s.x = at.x[i];
      std::vector<double> xm = at.x, xp = at.x;
      xm[i] = std::max(v.min, at.x[i] - h);
      xp[i] = std::min(v.max, at.x[i] + h);
      s.h_minus = at.x[i] - xm[i];
      s.h_plus = xp[i] - at.x[i];
      const Evaluation& em = evaluate(xm, "sensitivity", spec_.sampling.seed, true, true);
      s.f_minus = em.objective;
      s.feasible_minus = em.feasible;
      const Evaluation& ep = evaluate(xp, "sensitivity", spec_.sampling.seed, true, true);
      s.f_plus = ep.objective;
      s.feasible_plus = ep.feasible;
      const double dx = s.h_minus + s.h_plus;
      s.derivative = dx > 0 ? (s.f_plus - s.f_minus) / dx : 0;
      s.elasticity = at.objective != 0 ? s.derivative * s.x / at.objective : 0;
      out.push_back(s);
    }
    return out;
  }

 private:
  const model::Hand& start_;
  const OptimizationSpec& spec_;
  const MetricFunction& metrics_;
  const OptimizeOptions& opt_;
  double t0_;  // now() when the run started
  std::vector<int> fingers_;
  std::optional<std::vector<ConstraintValue>> palm_values_;  // fixed when no variable moves them
  std::optional<Journal> journal_;
  std::vector<Evaluation> history_;
  std::vector<double> reference_;
  std::vector<std::string> constraint_names_;
  int best_ = -1;
  int replayed_ = 0, fresh_ = 0, planned_ = 0;
  double fresh_seconds_ = 0;
  std::optional<Evaluation> start_probe_;  // the start, computed before the reference was known
  std::optional<StopSearch> pending_stop_;
  std::shared_ptr<InputError> pending_error_;
};

}  // namespace

uint64_t holdout_seed(const SamplingSpec& sampling) {
  // The run reads seeds sampling.seed … seed + replicates (the grasp analysis adds its own
  // streams to each, the same for every seed), the hold-out seeds h … h + sets − 1.
  const uint64_t run_first = sampling.seed;
  const uint64_t run_count = static_cast<uint64_t>(sampling.replicates) + 1;
  const uint64_t sets = static_cast<uint64_t>(sampling.holdout_factor);
  const auto overlaps = [&](uint64_t h) {
    for (uint64_t j = 0; j < sets; ++j)
      if (h + j - run_first < run_count) return true;  // unsigned: wraps for h + j < run_first
    return false;
  };
  uint64_t h = model::splitmix64(sampling.seed ^ 0x686f6c646f75742eull);  // "holdout."
  while (overlaps(h)) h = model::splitmix64(h);
  return h;
}

uint64_t postures_per_evaluation(const OptimizationSpec& spec) {
  std::vector<std::pair<std::vector<int>, int>> seen;
  for (const auto& t : spec.objective) {
    const auto key =
        std::make_pair(t.metric.config.fingers, static_cast<int>(t.metric.config.palm));
    if (std::find(seen.begin(), seen.end(), key) == seen.end()) seen.push_back(key);
  }
  return spec.sampling.samples * static_cast<uint64_t>(seen.size());
}

std::vector<int> objective_fingers(const OptimizationSpec& spec) {
  std::vector<int> f;
  for (const auto& t : spec.objective)
    for (int i : t.metric.config.fingers)
      if (std::find(f.begin(), f.end(), i) == f.end()) f.push_back(i);
  std::sort(f.begin(), f.end());
  return f;
}

MetricFunction grasp_metric_function(const model::Hand& start, const OptimizationSpec& spec,
                                     int threads) {
  const bool touches_palm = variables_move_palm(spec);
  bool any_folding = false;
  for (const auto& t : spec.objective)
    if (t.metric.config.palm == model::grasp::PalmMode::kFolding) any_folding = true;
  std::shared_ptr<const model::PalmTable> table;
  if (!touches_palm && any_folding)
    table = std::make_shared<model::PalmTable>(
        model::palm_fold_table(start, spec.sampling.palm_table_rows));
  std::vector<MetricSpec> metrics;
  for (const auto& t : spec.objective) metrics.push_back(t.metric);
  model::grasp::GraspOptions go;
  go.samples = spec.sampling.samples;
  go.tendon_tension_n = spec.sampling.tendon_tension_n;
  go.palm_table_rows = spec.sampling.palm_table_rows;
  go.threads = threads;
  return [metrics, go, table](const model::Hand& hand, uint64_t seed) {
    model::grasp::GraspOptions o = go;
    o.seed = seed;
    return evaluate_metrics(hand, metrics, o, table.get());
  };
}

OptimizationResult run_optimization(const model::Hand& start, const OptimizationSpec& spec,
                                    const MetricFunction& metrics, const OptimizeOptions& options) {
  // The start goes through the same hand-file edit as every design (so, e.g., a spring rate
  // variable turns that spring into a rate spring for every design alike).
  std::vector<double> x0;
  for (const auto& v : spec.variables) x0.push_back(model::get_hand_parameter(start, v.path));
  const model::Hand normalised = design_hand(start, spec, x0);
  Run run(normalised, spec, metrics, options);
  return run.run();
}

}  // namespace foldhand::optimize
