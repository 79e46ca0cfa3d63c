#include "model/workspace/reachable_workspace.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "model/geometry/convex_hull_3d.hpp"
#include "model/geometry/hull_prefilter.hpp"
#include "model/geometry/voxel_volume.hpp"
#include "model/kinematics/forward_kinematics.hpp"
#include "model/palm/palm_equilibrium.hpp"
#include "model/palm/palm_interpolator.hpp"
#include "model/util/parallel_for.hpp"
#include "model/util/standard_error.hpp"
#include "model/workspace/posture_sampler.hpp"

namespace foldhand::model {
namespace {

// One unit of work: the samples of one replicate of one finger.
struct Block {
  std::vector<Eigen::Vector3d> points;
  ConvexHull3 hull;
  std::vector<uint64_t> voxels;
};

}  // namespace

WorkspaceResult reachable_workspace(const Hand& hand, const WorkspaceOptions& opt,
                                    const PalmTable* palm_table) {
  if (opt.replicates < 1) throw std::invalid_argument("workspace: replicates must be ≥ 1");
  if (opt.samples < static_cast<uint64_t>(opt.replicates) * 4)
    throw std::invalid_argument("workspace: need at least 4 samples per replicate");
  if (!(opt.voxel_size_m > 0)) throw std::invalid_argument("workspace: voxel size must be > 0");
  const int threads = resolve_threads(opt.threads);
  const int n_fingers = static_cast<int>(hand.fingers.size());
  const int R = opt.replicates;
  const uint64_t per_rep = opt.samples / static_cast<uint64_t>(R);

  std::vector<FingerChain> chains;
  for (int f = 0; f < n_fingers; ++f) chains.push_back(make_finger_chain(hand, f));
  const PalmGeometry palm = make_palm_geometry(hand);
  const PalmState closed = closed_palm(palm);
  std::unique_ptr<PalmInterpolator> interp;
  if (opt.state == HandState::kFolding) {
    interp = std::make_unique<PalmInterpolator>(
        palm_table ? *palm_table : palm_fold_table(hand, opt.palm_table_rows));
  }

  // Stage 1: sample every (finger, replicate) block, with its own hull and voxel set.
  std::vector<Block> blocks(static_cast<size_t>(n_fingers * R));
  parallel_for(n_fingers * R, threads, [&](int b) {
    const int f = b / R, r = b % R;
    PostureSampler ps{&chains[f], opt.state, interp.get(),
                      closed.frame_angles[static_cast<size_t>(chains[f].frame)]};
    const int dims = ps.dims();
    // Finger f, replicate r: its own stream, so fingers and replicates are independent.
    const UnitCubeSampler sampler(opt.sampler, std::max(dims, 1), opt.seed,
                                  static_cast<uint64_t>(f) * 1024u + static_cast<uint64_t>(r));
    Block& blk = blocks[static_cast<size_t>(b)];
    blk.points.resize(per_rep);
    constexpr uint64_t kChunk = 4096;
    std::vector<double> u(kChunk * static_cast<uint64_t>(std::max(dims, 1)));
    double q[kMaxPhalanges + 2];
    for (uint64_t start = 0; start < per_rep; start += kChunk) {
      const uint64_t count = std::min(kChunk, per_rep - start);
      sampler.fill(start, count, u.data());
      for (uint64_t i = 0; i < count; ++i) {
        ps.posture(&u[i * static_cast<uint64_t>(std::max(dims, 1))], q);
        blk.points[start + i] = fingertip_position(chains[f], q);
      }
    }
    // Qhull on the samples not provably interior (model/geometry/hull_prefilter.hpp): the same
    // hull, a fraction of the points.
    blk.hull = convex_hull_3d(hull_candidates(blk.points));
    blk.voxels = voxel_keys(blk.points, opt.voxel_size_m);
  });

  WorkspaceResult result;
  result.options = opt;
  result.fingers.resize(static_cast<size_t>(n_fingers));
  // Stage 2: per finger, all N samples (hull of the replicates' hull vertices is the hull of all
  // their points; voxel sets merge).
  parallel_for(n_fingers, threads, [&](int f) {
    FingerWorkspace& fw = result.fingers[static_cast<size_t>(f)];
    fw.name = chains[f].name;
    std::vector<Eigen::Vector3d> verts;
    std::vector<std::vector<uint64_t>> vox;
    fw.min_m = Eigen::Vector3d::Constant(INFINITY);
    fw.max_m = Eigen::Vector3d::Constant(-INFINITY);
    for (int r = 0; r < R; ++r) {
      const Block& blk = blocks[static_cast<size_t>(f * R + r)];
      verts.insert(verts.end(), blk.hull.vertices.begin(), blk.hull.vertices.end());
      vox.push_back(blk.voxels);
      fw.volume.hull_replicates_m3.push_back(blk.hull.volume_m3);
      fw.volume.voxel_replicates_m3.push_back(voxel_volume(blk.voxels.size(), opt.voxel_size_m));
      for (const auto& p : blk.points) {
        fw.min_m = fw.min_m.cwiseMin(p);
        fw.max_m = fw.max_m.cwiseMax(p);
      }
    }
    // A finger whose fingertip set is flat (fixed state: planar flexion) has no hull volume.
    fw.volume.hull_m3 = verts.size() >= 4 ? convex_hull_3d(verts).volume_m3 : 0.0;
    fw.volume.voxel_m3 = voxel_volume(voxel_union(vox).size(), opt.voxel_size_m);
    fw.volume.hull_se_m3 = standard_error(fw.volume.hull_replicates_m3);
    fw.volume.voxel_se_m3 = standard_error(fw.volume.voxel_replicates_m3);
    if (opt.keep_points) {
      for (int r = 0; r < R; ++r) {
        const auto& pts = blocks[static_cast<size_t>(f * R + r)].points;
        fw.points.insert(fw.points.end(), pts.begin(), pts.end());
      }
    }
  });

  // Stage 3: the whole hand, per replicate and for all samples.
  std::vector<Eigen::Vector3d> all_verts;
  std::vector<std::vector<uint64_t>> all_vox;
  for (int r = 0; r < R; ++r) {
    std::vector<Eigen::Vector3d> verts;
    std::vector<std::vector<uint64_t>> vox;
    for (int f = 0; f < n_fingers; ++f) {
      const Block& blk = blocks[static_cast<size_t>(f * R + r)];
      const auto& src = blk.hull.degenerate ? blk.points : blk.hull.vertices;
      verts.insert(verts.end(), src.begin(), src.end());
      vox.push_back(blk.voxels);
    }
    const ConvexHull3 h = convex_hull_3d(verts);
    result.hand.hull_replicates_m3.push_back(h.volume_m3);
    const auto u = voxel_union(vox);
    result.hand.voxel_replicates_m3.push_back(voxel_volume(u.size(), opt.voxel_size_m));
    all_verts.insert(all_verts.end(), h.vertices.begin(), h.vertices.end());
    all_vox.push_back(u);
  }
  result.hand.hull_m3 = convex_hull_3d(all_verts).volume_m3;
  result.hand.voxel_m3 = voxel_volume(voxel_union(all_vox).size(), opt.voxel_size_m);
  result.hand.hull_se_m3 = standard_error(result.hand.hull_replicates_m3);
  result.hand.voxel_se_m3 = standard_error(result.hand.voxel_replicates_m3);
  return result;
}

}  // namespace foldhand::model
