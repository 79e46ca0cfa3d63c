// The optimisation's result.json (see optimization_report.hpp): the spec, the start and the
// optimum, the hold-out re-evaluation, constraints, sensitivities, springs and sizing.
#include <nlohmann/json.hpp>

#include "model/hand/hand_yaml.hpp"
#include "model/io/version.hpp"
#include "studies/optimization/optimization_report.hpp"

namespace foldhand::studies {

namespace {

using Json = nlohmann::ordered_json;
using optimize::OptimizationResult;
using optimize::OptimizationSpec;

Json holdout_term_json(const optimize::HoldoutTerm& t) {
  return {{"start_mean", t.start_mean},
          {"start_se", t.start_se},
          {"best_mean", t.best_mean},
          {"best_se", t.best_se},
          {"gain", t.gain},
          {"gain_se", t.gain_se},
          {"gain_se_paired", t.gain_se_paired},
          {"one_set_sd", t.one_set_sd},
          {"in_sample_gain", t.in_sample_gain}};
}

Json objective_terms_json(const OptimizationSpec& spec, const OptimizationResult& r) {
  Json terms = Json::array();
  for (size_t k = 0; k < spec.objective.size(); ++k) {
    Json t = {{"metric", optimize::metric_label(spec.objective[k].metric)},
              {"weight", spec.objective[k].weight},
              {"reference", r.reference[k]},
              {"start", r.start.metrics.at(k)},
              {"best", r.best.metrics.at(k)}};
    if (k < r.best_replicates.metric_sd.size()) {
      t["start_replicate_mean"] = r.start_replicates.metric_mean[k];
      t["start_replicate_sd"] = r.start_replicates.metric_sd[k];
      t["best_replicate_mean"] = r.best_replicates.metric_mean[k];
      t["best_replicate_sd"] = r.best_replicates.metric_sd[k];
    }
    terms.push_back(t);
  }
  return terms;
}

Json holdout_json(const OptimizationSpec& spec, const optimize::HoldoutSummary& h) {
  Json hj = {{"criterion",
              "holds when gain > 2 gain_se (gain_se combined: sqrt(start_se^2 + "
              "best_se^2), se = sd over the sets / sqrt(sets))"},
             {"seed", h.seed},
             {"seed_derivation",
              "splitmix64(sampling.seed ^ 0x686f6c646f75742e), moved on "
              "while any set's seed is one the run uses"},
             {"seeds", h.seeds},
             {"sets", h.seeds.size()},
             {"samples_per_set", h.samples_per_set},
             {"samples", h.samples},
             {"error", h.error}};
  if (h.error.empty()) {
    hj["start_objective"] = h.start_objective;
    hj["best_objective"] = h.best_objective;
    hj["objective"] = holdout_term_json(h.objective);
    Json mt = Json::array();
    for (size_t k = 0; k < h.metrics.size() && k < spec.objective.size(); ++k) {
      Json t = holdout_term_json(h.metrics[k]);
      t["metric"] = optimize::metric_label(spec.objective[k].metric);
      mt.push_back(t);
    }
    hj["metrics"] = mt;
    hj["holds"] = h.holds;
  }
  return hj;
}

Json sensitivities_json(const OptimizationResult& r) {
  Json sens = Json::array();
  for (const auto& s : r.sensitivities)
    sens.push_back({{"path", s.path},
                    {"x", s.x},
                    {"f_minus", s.f_minus},
                    {"f_plus", s.f_plus},
                    {"h_minus", s.h_minus},
                    {"h_plus", s.h_plus},
                    {"feasible_minus", s.feasible_minus},
                    {"feasible_plus", s.feasible_plus},
                    {"derivative", s.derivative},
                    {"elasticity", s.elasticity}});
  return sens;
}

Json springs_json(const std::vector<SpringSuggestion>& springs) {
  Json sp = Json::array();
  for (const auto& s : springs)
    sp.push_back({{"path", s.path},
                  {"rate", s.rate},
                  {"spring", s.spring},
                  {"rate_error", s.rate_error},
                  {"stress_margin", s.stress_margin},
                  {"note", s.note}});
  return sp;
}

Json sizing_json(const OptimizationSpec& spec, const SizingOutcome& sizing) {
  Json sz = {{"status", sizing.result.status},
             {"converged", sizing.result.converged},
             {"error", sizing.error},
             {"fingertip_force_target_n", spec.sizing.fingertip_force_n},
             {"objective", sizing.objective},
             {"metrics", sizing.metrics},
             {"sized_hand_sha256", model::canonical_hand_sha256(sizing.result.sized_hand)}};
  Json fingers = Json::array();
  for (const auto& f : sizing.result.fingers)
    fingers.push_back({{"finger", f.finger},
                       {"status", f.status},
                       {"dorsal_rate_n_per_m_before", f.dorsal_rate_before_n_per_m},
                       {"dorsal_rate_n_per_m", f.dorsal_rate_n_per_m},
                       {"pulley_radius_m_before", f.pulley_radius_before_m},
                       {"pulley_radius_m", f.pulley_radius_m},
                       {"tendon_tension_n_before", f.tendon_tension_before_n},
                       {"tendon_tension_n", f.tendon_tension_n},
                       {"servo_torque_nm_before", f.servo_torque_before_nm},
                       {"servo_torque_nm", f.servo_torque_nm},
                       {"fingertip_force_n", f.fingertip_force_n},
                       {"active", f.active},
                       {"blocking", f.blocking}});
  sz["fingers"] = fingers;
  return sz;
}

}  // namespace

std::string optimization_result_json(const OptimizationSpec& spec, const std::string& hand_source,
                                     const std::string& hand_sha256, const OptimizationResult& r,
                                     const std::vector<SpringSuggestion>& springs,
                                     const std::optional<SizingOutcome>& sizing) {
  Json j;
  j["tool"] = "foldhand optimize";
  j["version"] = kVersion;
  j["spec"] = spec.source;
  j["spec_sha256"] = spec.text_sha256;
  j["hand"] = hand_source;
  j["hand_sha256"] = hand_sha256;
  j["optimized_hand_sha256"] = model::canonical_hand_sha256(r.best_hand);
  j["sampling"] = {{"samples", spec.sampling.samples},
                   {"seed", spec.sampling.seed},
                   {"replicates", spec.sampling.replicates},
                   {"sampler", "sobol (Owen-scrambled)"},
                   {"palm_table_rows", spec.sampling.palm_table_rows},
                   {"tendon_tension_n", spec.sampling.tendon_tension_n}};
  j["algorithm"] = {{"global", spec.algorithm.global},
                    {"local", spec.algorithm.local},
                    {"global_evaluations", spec.algorithm.global_evaluations},
                    {"local_evaluations", spec.algorithm.local_evaluations},
                    {"max_wall_s", spec.algorithm.max_wall_s},
                    {"seed", spec.algorithm.seed}};
  Json vars = Json::array();
  for (size_t i = 0; i < spec.variables.size(); ++i)
    vars.push_back({{"path", spec.variables[i].path},
                    {"min", spec.variables[i].min},
                    {"max", spec.variables[i].max},
                    {"start", r.x_start[i]},
                    {"best", r.x_best[i]}});
  j["variables"] = vars;
  j["objective_terms"] = objective_terms_json(spec, r);
  j["objective"] = {{"start", r.start.objective},
                    {"best", r.best.objective},
                    {"gain", r.best.objective - r.start.objective},
                    {"start_replicates", r.start_replicates.objective},
                    {"best_replicates", r.best_replicates.objective},
                    {"sampling_sd_start", r.start_replicates.sd},
                    {"sampling_sd_best", r.best_replicates.sd}};
  j["holdout"] = holdout_json(spec, r.holdout);
  // What one evaluation costs; "seconds" is a measured duration (differs between runs).
  j["evaluation_cost"] = {{"postures", optimize::postures_per_evaluation(spec)},
                          {"seconds", seconds_per_evaluation(r)}};
  Json cons = Json::array();
  for (const auto& c : r.best.constraints)
    cons.push_back(
        {{"name", c.name}, {"g", c.g}, {"value", c.value}, {"limit", c.limit}, {"unit", c.unit}});
  j["constraints_at_best"] = cons;
  j["sensitivities"] = sensitivities_json(r);
  j["springs"] = springs_json(springs);
  if (sizing) j["sizing"] = sizing_json(spec, *sizing);
  j["evaluations"] = r.evaluations;
  j["replayed_from_journal"] = r.replayed;
  j["best_evaluation"] = r.best.index;
  j["wall_s"] = r.wall_s;
  j["stop_reason"] = r.stop_reason;
  return j.dump(2) + "\n";
}

}  // namespace foldhand::studies
