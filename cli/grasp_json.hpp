#pragma once
// JSON of a grasp analysis, shared by `grasp` and `table1`.
#include <nlohmann/json.hpp>

#include "model/grasp/grasp_workspace.hpp"
#include "model/io/version.hpp"

namespace foldhand::cli {

inline nlohmann::ordered_json summary_json(const model::grasp::Summary& s) {
  return {{"mean", s.mean}, {"geometric_mean", s.geometric_mean},
          {"p10", s.p10},   {"p50", s.p50},
          {"p90", s.p90},   {"zeros", s.zeros}};
}

inline nlohmann::ordered_json grasp_result_json(const model::grasp::GraspResult& r) {
  nlohmann::ordered_json j;
  std::vector<int> cfg;
  for (int f : r.config.fingers) cfg.push_back(f + 1);
  j["version"] = kVersion;
  j["config"] = cfg;
  j["palm"] = model::grasp::palm_mode_name(r.config.palm);
  j["samples"] = r.samples;
  j["seed"] = r.options.seed;
  j["sampler"] = model::sampler_kind_name(r.options.sampler);
  j["replicates"] = r.options.replicates;
  j["tendon_tension_n"] = r.options.tendon_tension_n;
  j["instances"] = r.instances;
  if (r.options.estimator != model::grasp::GraspEstimator::kPlain) {
    j["estimator"] = model::grasp::grasp_estimator_name(r.options.estimator);
    j["tested"] = r.tested;
  }
  if (r.options.estimator == model::grasp::GraspEstimator::kRefined)
    j["refined_instances"] = r.refined_instances;
  j["eta"] = r.eta;
  j["eta_se"] = r.eta_se;
  j["eta_voxel"] = r.eta_voxel;
  j["grasp_hull_m3"] = r.grasp_hull_m3;
  j["reach_hull_m3"] = r.reach_hull_m3;
  j["mssv"] = r.quality.ssv.mean;
  j["mvm"] = r.quality.vm.mean;
  j["ssv"] = summary_json(r.quality.ssv);
  j["vm"] = summary_json(r.quality.vm);
  j["isotropy"] = summary_json(r.quality.isotropy);
  if (r.options.compute_epsilon) {
    j["epsilon"] = summary_json(r.quality.epsilon);
    j["force_closure_fraction"] = r.quality.force_closure_fraction;
  }
  j["units"] = "grasp matrix in metres";
  return j;
}

}  // namespace foldhand::cli
