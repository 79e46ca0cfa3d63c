#pragma once
// The metrics a design study or an optimiser asks of a hand variant: η, MSSV, MVM (Eq. 5, 7, 8)
// of a grasp configuration Ω in a palm mode, by model/grasp/grasp_workspace.hpp. Several metrics of
// the same (Ω, palm) share one grasp analysis, and all folding ones share one palm fold table.
//
// In spec files (optimisation specs, sweep files) a metric is a mapping
//   {metric: eta | eta_voxel | mssv | mvm | instances, config: [1, 2, 3], palm: adducted | folding}
// with the paper's 1-based finger numbers; `palm` defaults to folding.
//
// Sweeps also take the in-hand rotation of Sec. III.C (model/inhand, Ω = {1, 2, 3} while the palm
// opens over its full travel, default InHandOptions):
//   {metric: inhand_travel | inhand_rotation_deg | inhand_translation_mm, diameter_mm: 65, mass_g:
//   11}
// inhand_travel is the palm fraction the grasp held to (1: the whole travel; 0: no grasp, or lost
// at lift-off); rotation (signed, right-hand about +z) and translation are those of the last
// equilibrium, not finite when there was no grasp. They are step functions of the design (a grasp
// held or lost), so optimisation specs reject them.
#include <initializer_list>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "model/grasp/grasp_workspace.hpp"
#include "model/hand/hand.hpp"
#include "model/inhand/inhand_simulation.hpp"

namespace foldhand::optimize {

enum class Metric {
  kEta,
  kEtaVoxel,
  kMssv,
  kMvm,
  kInstances,
  kInHandTravel,
  kInHandRotationDeg,
  kInHandTranslationMm
};
bool is_inhand_metric(Metric m);

struct MetricSpec {
  Metric metric = Metric::kEta;
  model::grasp::GraspConfiguration config;  // in-hand metrics: Ω = {1, 2, 3}, folding
  model::inhand::InHandObject object;       // in-hand metrics only: the sphere
};

const char* metric_name(Metric m);
// "eta(1,2,3;F)", "inhand_travel(65mm,11g)": the column name in tables and CSV files.
std::string metric_label(const MetricSpec& m);

// Parses one metric mapping; errors name `file`, the node's line and `key` (e.g. "objective[0]").
// `extra_keys` are further keys the caller reads from the same mapping (e.g. "weight").
MetricSpec parse_metric(const YAML::Node& node, const model::Hand& hand, const std::string& file,
                        const std::string& key, std::initializer_list<const char*> extra_keys = {});

// As evaluate_metrics below, with a fold table computed once by the caller for every folding
// metric (an optimiser whose variables do not touch the palm reuses one table for all designs).
std::vector<double> evaluate_metrics(const model::Hand& hand,
                                     const std::vector<MetricSpec>& metrics,
                                     const model::grasp::GraspOptions& options,
                                     const model::PalmTable* palm_table);

// One value per spec, in order. Deterministic for a fixed options.seed (common random numbers).
// Throws std::runtime_error if the model fails (e.g. the palm equilibrium has no solution).
std::vector<double> evaluate_metrics(const model::Hand& hand,
                                     const std::vector<MetricSpec>& metrics,
                                     const model::grasp::GraspOptions& options);

}  // namespace foldhand::optimize
