#pragma once
// Reachable workspace of the hand (Sec. III.A, Fig. 3b–d): the set of fingertip positions over all
// feasible postures of every finger in a hand state, estimated by Monte Carlo. The hand's set is
// the union of the fingers' sets. Volumes by Quickhull (convex hull of the samples; the paper's
// estimator) and by voxel occupancy (no concavities filled); the standard errors come from R
// independent replicates (independent scrambles / streams) of N/R samples each.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "model/hand/hand.hpp"
#include "model/palm/palm_table.hpp"
#include "model/sampling/unit_cube_sampler.hpp"
#include "model/workspace/hand_state.hpp"

namespace foldhand::model::inline workspace {

struct WorkspaceOptions {
  HandState state = HandState::kFolding;
  uint64_t samples = 1u << 18;  // per finger, split over the replicates
  uint64_t seed = 1;
  SamplerKind sampler = SamplerKind::kSobol;
  int replicates = 4;
  double voxel_size_m = 2e-3;
  int palm_table_rows = 65;
  int threads = 0;           // 0: all hardware threads
  bool keep_points = false;  // keep the samples (for PLY export and plots)
  // Samples held in memory at once per (finger, replicate) block: a longer block is drawn and
  // reduced in pieces of this many (the same hull and voxel set to rounding), so memory stays
  // about 24 B × stream_block per thread whatever the sample count (issue 19, limits).
  uint64_t stream_block = 1u << 20;
  // Called as each (finger, replicate) block of samples is done — from the worker threads, one
  // call at a time — with the blocks done and their total: long runs show progress on stderr.
  std::function<void(int done, int total)> progress;
};

struct VolumeEstimate {
  double hull_m3 = 0;  // from all N samples
  double voxel_m3 = 0;
  double hull_se_m3 = 0;  // sd over replicates / √R
  double voxel_se_m3 = 0;
  std::vector<double> hull_replicates_m3;
  std::vector<double> voxel_replicates_m3;
};

struct FingerWorkspace {
  std::string name;
  VolumeEstimate volume;
  Eigen::Vector3d min_m = Eigen::Vector3d::Zero(), max_m = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> points;  // when keep_points
};

struct WorkspaceResult {
  WorkspaceOptions options;
  std::vector<FingerWorkspace> fingers;
  VolumeEstimate hand;  // union of the fingers' sets
};

// `palm_table` (optional) supplies the fold table for the folding state; it is solved from the
// hand (options.palm_table_rows rows) when absent. A caller evaluating one hand many times passes
// it once: each table row is an equilibrium solve (model/palm/palm_solver.hpp; bench_model).
WorkspaceResult reachable_workspace(const Hand& hand, const WorkspaceOptions& options,
                                    const PalmTable* palm_table = nullptr);

}  // namespace foldhand::model::inline workspace
