#pragma once
// The object-independent grasping workspace and grasp metrics of a configuration Ω (Sec. III.A–B):
// sample hand postures; in each, every phalanx of every finger of Ω is a contact candidate, the
// finger statics decide which stay in contact (C_i), the object centre is the contacts' centroid
// (the paper's assumption) and the posture is a grasp instance when every finger of Ω touches and
// the wrench balance is achievable within the friction cones (grasp_feasibility.hpp). Then
//   P   = the contact points of all instances                            (Eq. 2)
//   η   = V_P / V_r, V_r the volume of all contact candidates' positions (Eq. 5), same estimator,
//         same hand state
//   MSSV, MVM = means of σ_min(G) and √det(GGᵀ) over instances            (Eq. 6–8; G in metres)
#include <cstdint>
#include <string>
#include <vector>

#include "model/grasp/grasp_configuration.hpp"
#include "model/grasp/grasp_feasibility.hpp"
#include "model/grasp/quality_aggregate.hpp"
#include "model/hand/hand.hpp"
#include "model/palm/palm_table.hpp"
#include "model/sampling/unit_cube_sampler.hpp"

namespace foldhand::model::grasp {

struct GraspOptions {
  uint64_t samples = 1u << 14;  // postures, split over the replicates
  uint64_t seed = 1;
  SamplerKind sampler = SamplerKind::kSobol;
  int replicates = 4;
  double tendon_tension_n = 5.0;  // nominal flexor tension on every finger of Ω
  double friction_mu = -1;        // < 0: the hand's contact.friction_mu
  double feasibility_tolerance = 1e-3;
  bool compute_epsilon = false;  // Ferrari–Canny ε per instance (6-D hull; slower)
  double voxel_size_m = 2e-3;
  int palm_table_rows = 65;
  int threads = 0;
  bool keep_points = false;  // return the grasping workspace's points (Fig. 3e plots)
};

struct GraspResult {
  GraspConfiguration config;
  GraspOptions options;
  uint64_t samples = 0;
  uint64_t instances = 0;  // feasible grasps
  double eta = 0, eta_se = 0;
  double eta_voxel = 0;
  double grasp_hull_m3 = 0, reach_hull_m3 = 0;
  double grasp_voxel_m3 = 0, reach_voxel_m3 = 0;
  std::vector<double> eta_replicates;
  QualityAggregate quality;                   // quality.ssv.mean = MSSV, quality.vm.mean = MVM
  std::vector<Eigen::Vector3d> grasp_points;  // P (Eq. 2), with keep_points: every instance's
                                              // contacts, replicate by replicate
};

GraspResult grasp_analysis(const Hand& hand, const GraspConfiguration& config,
                           const GraspOptions& options, const PalmTable* palm_table = nullptr);

}  // namespace foldhand::model::grasp
