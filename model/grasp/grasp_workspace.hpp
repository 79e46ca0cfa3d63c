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
//
// Two estimators of P and of the means (GraspEstimator). kPlain tests every posture of V_r's
// uniform point set. Only 0.02–0.25 % of uniform postures are grasps (default hand), yet
// within ±0.1 of one in every coordinate of the unit cube 20–40 % are, so kAdaptive (the
// opt-in) spends its tests where grasps are: per replicate it tests the first `explore_fraction`
// of the uniform postures, then draws `adaptive_fraction` more in `adaptive_rounds` rounds from
// the defensive mixture (Hesterberg 1995)
//   q(u) = α + (1 − α) · (1/K) Σ_k Box_k(u)
// of the uniform density and boxes of half-width h about the K grasps found so far in that
// replicate (at most max_kernel_centres of them; q = 1 before the first). Every tested posture
// passes the same full test, so every grasp point is a point of P and the hull of P's samples
// converges to the same V_P as kPlain's, from below, with many more points (the plain hull is
// far from converged at 10^5 postures). MSSV and MVM are self-normalised importance-sampling means
// with weights p/q = 1/q(u) (≤ 1/α); V_r comes from all the uniform postures, as in kPlain.
// Replicates adapt independently, so their spread is still an honest error estimate.
// Measured (default hand, 10^5 postures a cell): 10–40× the instances of kPlain from a quarter of
// the tests, but the weights are very uneven (Kish's effective instances 3–20, below kPlain's
// counts), because the boxes cover a tiny part of the grasp region; and its η can fall below
// kPlain's (0.342 vs 0.399 on a 2^17 cell) when exploration misses a grasp region. So it is not
// the default; the plain estimator with the certified pre-filter is.
//
// kRefined (opt-in) keeps kPlain's uniform stage whole (instances, MSSV, MVM, V_r's samples are
// kPlain's) and then grows P only: `refine_fraction` more postures per replicate in
// `refine_rounds` rounds, each uniform in the box of half-width `refine_half_width` (clipped to
// the cube) about a seed, a grasp found so far with a contact among the vertices of the hull of
// the replicate's P — the grasps whose neighbourhoods can move that hull. Their grasps' contacts
// join P and, being contact candidates, V_r, so η ≤ 1 and it is a lower bound of the same limit
// as kPlain's; no weights are needed, since a hull needs points of P, not a density. Measured
// (bench/bench_grasp_estimator.cpp): at 10^5 postures η above kPlain's at 1.6·10^6, for 1.4–1.8×
// kPlain's CPU. Not the default because its rounds follow each design's own grasps, which
// undoes the optimiser's common random numbers (README, "η converges slowly").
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

enum class GraspEstimator { kPlain, kAdaptive, kRefined };
// "plain" | "adaptive" | "refined"
GraspEstimator parse_grasp_estimator(const std::string& name);
const char* grasp_estimator_name(GraspEstimator e);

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
  // The voxel estimates beside the hull ones (eta_voxel, *_voxel_m3); false leaves them 0 and
  // skips their keys (a caller that reads only the hull η, MSSV and MVM: the optimiser).
  bool voxel_estimate = true;
  int palm_table_rows = 65;
  int threads = 0;
  bool keep_points = false;  // return the grasping workspace's points (Fig. 3e plots)
  // Dual-search steps of the certified pre-filter before each wrench balance (< 0: off). It
  // rejects only postures wrench_balance rejects, so the results do not depend on it.
  int prefilter_iterations = 20;
  // Before Qhull, drop the contact candidates of a replicate's later blocks that are certified
  // inside the hull of its block 0's (which stay in the merge): the same V_r hull, Qhull on a
  // fraction of the points. false: Qhull on every block's candidates (the tests' reference).
  bool reach_pilot_filter = true;
  // Audit (tests): also run wrench_balance on every posture the pre-filter rejects and count
  // those it would have accepted (GraspResult::prefilter_false_rejections; must stay 0).
  bool audit_prefilter = false;
  GraspEstimator estimator = GraspEstimator::kPlain;
  // kAdaptive's budget, as fractions of the postures of a replicate, and its proposal. Chosen on
  // the default hand (bench/bench_grasp_estimator.cpp): h = 0.1 keeps 20–40 % of the proposals
  // grasps; α = 0.2 bounds the weights by 5 and keeps searching the whole cube.
  double explore_fraction = 0.125;
  double adaptive_fraction = 0.125;
  int adaptive_rounds = 4;
  double kernel_half_width = 0.1;
  double defensive_fraction = 0.2;
  int max_kernel_centres = 256;
  // kRefined's budget: refine_fraction of a replicate's postures more, in refine_rounds rounds,
  // each posture uniform in the box of half-width refine_half_width (unit-cube coordinates, so a
  // fraction of every joint's range) about a grasp on P's hull. Chosen on the default hand
  // (bench/bench_grasp_estimator.cpp).
  double refine_fraction = 0.1;
  int refine_rounds = 4;
  double refine_half_width = 0.3;
};

struct GraspResult {
  GraspConfiguration config;
  GraspOptions options;
  uint64_t samples = 0;
  uint64_t instances = 0;           // feasible grasps (of the uniform postures for kRefined)
  uint64_t refined_instances = 0;   // kRefined: the grasps its rounds added to P
  uint64_t tested = 0;              // postures given the full grasp test (= samples for kPlain)
  uint64_t prefilter_rejected = 0;  // postures the dual pre-filter proved infeasible
  uint64_t prefilter_false_rejections = 0;  // with audit_prefilter: of those, balance-feasible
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
