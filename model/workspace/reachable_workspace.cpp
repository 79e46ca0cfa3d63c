#include "model/workspace/reachable_workspace.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "model/geometry/convex_hull_3d.hpp"
#include "model/geometry/hull_prefilter.hpp"
#include "model/geometry/planar_hull.hpp"
#include "model/geometry/voxel_volume.hpp"
#include "model/kinematics/forward_kinematics.hpp"
#include "model/palm/palm_equilibrium.hpp"
#include "model/palm/palm_interpolator.hpp"
#include "model/util/parallel_for.hpp"
#include "model/util/standard_error.hpp"
#include "model/workspace/fingertip_batch.hpp"
#include "model/workspace/posture_sampler.hpp"

namespace foldhand::model::inline workspace {
namespace {

// One unit of work: the samples of one replicate of one finger.
struct Block {
  std::vector<Eigen::Vector3d> points;  // kept only when needed (keep_points, flat hull)
  ConvexHull3 hull;
  std::vector<uint64_t> voxels;
  Eigen::Vector3d min_m = Eigen::Vector3d::Constant(INFINITY);
  Eigen::Vector3d max_m = Eigen::Vector3d::Constant(-INFINITY);
};

// Free sample buffers, shared by the threads of one call.
class BufferPool {
 public:
  std::vector<Eigen::Vector3d> take() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (free_.empty()) return {};
    std::vector<Eigen::Vector3d> v = std::move(free_.back());
    free_.pop_back();
    return v;
  }
  void give(std::vector<Eigen::Vector3d> v) {
    const std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(v));
  }

 private:
  std::mutex mutex_;
  std::vector<std::vector<Eigen::Vector3d>> free_;
};

void check_workspace_options(const WorkspaceOptions& opt) {
  if (opt.replicates < 1) throw std::invalid_argument("workspace: replicates must be ≥ 1");
  if (opt.samples < static_cast<uint64_t>(opt.replicates) * 4)
    throw std::invalid_argument("workspace: need at least 4 samples per replicate");
  if (!(opt.voxel_size_m > 0)) throw std::invalid_argument("workspace: voxel size must be > 0");
  if (opt.stream_block < 1024)
    throw std::invalid_argument("workspace: stream_block must be ≥ 1024 samples");
}

// One (finger, replicate) block: `per_rep` fingertips drawn from `sampler`, reduced to the
// block's bounds, hull and voxel set. `points` and `kept` are reused buffers (the samples, the
// filter's output). A block longer than `stream_block` is drawn and reduced piece by piece, so
// memory does not grow with the sample count (issue 19, limits): the hull of the pieces' hull
// vertices (a flat piece: its 2-D hull's points) is the hull of all the samples, and voxel sets
// merge.
void draw_block(Block& blk, const FingerChain& chain, const PostureSampler& ps,
                const UnitCubeSampler& sampler, const WorkspaceOptions& opt, uint64_t per_rep,
                std::vector<Eigen::Vector3d>& points, std::vector<Eigen::Vector3d>& kept) {
  const int dims = ps.dims();
  constexpr uint64_t kChunk = 4096;
  std::vector<double> u(kChunk * static_cast<uint64_t>(std::max(dims, 1)));
  std::vector<double> q(kChunk * kPostureStride);
  const uint64_t piece = std::min(per_rep, opt.stream_block);
  std::vector<Eigen::Vector3d> carry;  // extreme points of the pieces drawn so far
  for (uint64_t p0 = 0; p0 < per_rep; p0 += piece) {
    const uint64_t n = std::min(piece, per_rep - p0);
    points.resize(n);
    for (uint64_t start = 0; start < n; start += kChunk) {
      const uint64_t count = std::min(kChunk, n - start);
      sampler.fill(p0 + start, count, u.data());
      for (uint64_t i = 0; i < count; ++i)
        ps.posture(&u[i * static_cast<uint64_t>(std::max(dims, 1))], &q[i * kPostureStride]);
      fingertip_positions(chain, q.data(), count, &points[start]);
    }
    for (const auto& p : points) {
      blk.min_m = blk.min_m.cwiseMin(p);
      blk.max_m = blk.max_m.cwiseMax(p);
    }
    if (n == per_rep) {
      // The whole block at once. Qhull on the samples not provably interior
      // (model/geometry/hull_prefilter.hpp): the same hull, a fraction of the points.
      hull_candidates(points, kept);
      blk.hull = convex_hull_3d(kept);
      blk.voxels = voxel_keys(points, opt.voxel_size_m);
      if (opt.keep_points || blk.hull.degenerate) blk.points = points;
      return;
    }
    blk.voxels = voxel_union({std::move(blk.voxels), voxel_keys(points, opt.voxel_size_m)});
    hull_candidates(points, kept);
    ConvexHull3 h = convex_hull_3d(kept);
    const std::vector<Eigen::Vector3d> ext =
        h.degenerate ? planar_hull_points(points) : std::move(h.vertices);
    carry.insert(carry.end(), ext.begin(), ext.end());
    if (opt.keep_points) blk.points.insert(blk.points.end(), points.begin(), points.end());
    if (carry.size() > piece) {  // keep the carried extremes bounded too
      ConvexHull3 c = convex_hull_3d(carry);
      carry = c.degenerate ? planar_hull_points(carry) : std::move(c.vertices);
    }
    if (p0 + n == per_rep) {
      blk.hull = convex_hull_3d(carry);
      if (blk.hull.degenerate && !opt.keep_points) blk.points = std::move(carry);
    }
  }
}

// Finger f over all its replicates: the hull of the replicates' hull vertices is the hull of all
// their points; voxel sets merge.
void finger_workspace(FingerWorkspace& fw, const std::vector<Block>& blocks, int f, int R,
                      const WorkspaceOptions& opt) {
  std::vector<Eigen::Vector3d> verts;
  std::vector<const std::vector<uint64_t>*> vox;  // read in place, not copied
  fw.min_m = Eigen::Vector3d::Constant(INFINITY);
  fw.max_m = Eigen::Vector3d::Constant(-INFINITY);
  for (int r = 0; r < R; ++r) {
    const Block& blk = blocks[static_cast<size_t>(f * R + r)];
    verts.insert(verts.end(), blk.hull.vertices.begin(), blk.hull.vertices.end());
    vox.push_back(&blk.voxels);
    fw.volume.hull_replicates_m3.push_back(blk.hull.volume_m3);
    fw.volume.voxel_replicates_m3.push_back(voxel_volume(blk.voxels.size(), opt.voxel_size_m));
    fw.min_m = fw.min_m.cwiseMin(blk.min_m);
    fw.max_m = fw.max_m.cwiseMax(blk.max_m);
  }
  // A finger whose fingertip set is flat (fixed state: planar flexion) has no hull volume.
  // (The replicates' vertices lie near the hull's surface: the interior filter drops few of them,
  // and a different Qhull input would move the volume's last digit, so they go in as they are.)
  fw.volume.hull_m3 = verts.size() >= 4 ? convex_hull_3d(verts).volume_m3 : 0.0;
  fw.volume.voxel_m3 = voxel_volume(voxel_union_size(vox), opt.voxel_size_m);
  fw.volume.hull_se_m3 = standard_error(fw.volume.hull_replicates_m3);
  fw.volume.voxel_se_m3 = standard_error(fw.volume.voxel_replicates_m3);
  if (opt.keep_points) {
    for (int r = 0; r < R; ++r) {
      const auto& pts = blocks[static_cast<size_t>(f * R + r)].points;
      fw.points.insert(fw.points.end(), pts.begin(), pts.end());
    }
  }
}

// The whole hand in replicate r: the hull of every finger's block (its vertices, or a flat
// block's points) and the number of cells in the union of their voxels.
void replicate_hand(ConvexHull3& hull, size_t& voxel_cells, const std::vector<Block>& blocks, int r,
                    int R, int n_fingers) {
  std::vector<Eigen::Vector3d> verts;
  std::vector<const std::vector<uint64_t>*> vox;
  for (int f = 0; f < n_fingers; ++f) {
    const Block& blk = blocks[static_cast<size_t>(f * R + r)];
    const auto& src = blk.hull.degenerate ? blk.points : blk.hull.vertices;
    verts.insert(verts.end(), src.begin(), src.end());
    vox.push_back(&blk.voxels);
  }
  hull = convex_hull_3d(verts);
  voxel_cells = voxel_union_size(vox);
}

}  // namespace

WorkspaceResult reachable_workspace(const Hand& hand, const WorkspaceOptions& opt,
                                    const PalmTable* palm_table) {
  check_workspace_options(opt);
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

  // Stage 1: sample every (finger, replicate) block, with its own hull and voxel set. Stage 2:
  // per finger, all N samples. Stage 3: the whole hand, per replicate, then for all samples.
  // One parallel loop over all of them, with no barrier between the stages: a merge waits only
  // for the tasks it reads, and the tasks are claimed in an order that puts each merge soon after
  // what it needs (schedule below), so merges run while the other threads still sample. Every
  // task writes its own slot, and a merge reads only finished ones, so results do not depend on
  // the thread count or the order. Tasks are claimed in order and every task comes after those it
  // waits for, which are therefore running or done: no deadlock.
  const int NB = n_fingers * R;
  std::vector<Block> blocks(static_cast<size_t>(NB));
  std::vector<std::atomic<bool>> block_done(static_cast<size_t>(NB));
  for (auto& d : block_done) d.store(false, std::memory_order_relaxed);
  const auto wait_for = [&](int b) {
    while (!block_done[static_cast<size_t>(b)].load(std::memory_order_acquire))
      std::this_thread::yield();
  };
  // Two pools: a filter output holds only the kept points' pages, and taken as a sample buffer it
  // would touch the rest fresh.
  BufferPool sample_buffers, kept_buffers;
  std::mutex progress_mutex;
  int blocks_done = 0;
  const auto sample_block = [&](int f, int r) {
    const int b = f * R + r;  // the block's slot (finger-major, as the merges read them)
    const PostureSampler ps{&chains[f], opt.state, interp.get(),
                            closed.frame_angles[static_cast<size_t>(chains[f].frame)]};
    // Finger f, replicate r: its own stream, so fingers and replicates are independent.
    const UnitCubeSampler sampler(opt.sampler, std::max(ps.dims(), 1), opt.seed,
                                  static_cast<uint64_t>(f) * 1024u + static_cast<uint64_t>(r));
    // Sample buffers reused across blocks (at most one per thread): a fresh 1.5 MB vector per
    // block paid its page faults every time (≈ 12 % of a 2^18 run before issue 18).
    // The filter's output too: it landed in fresh pages each block.
    std::vector<Eigen::Vector3d> points = sample_buffers.take(), kept = kept_buffers.take();
    draw_block(blocks[static_cast<size_t>(b)], chains[f], ps, sampler, opt, per_rep, points, kept);
    sample_buffers.give(std::move(points));
    kept_buffers.give(std::move(kept));
    block_done[static_cast<size_t>(b)].store(true, std::memory_order_release);
    if (opt.progress) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      opt.progress(++blocks_done, NB);
    }
  };

  WorkspaceResult result;
  result.options = opt;
  result.options.progress = nullptr;  // the caller's callback, not a result
  result.fingers.resize(static_cast<size_t>(n_fingers));
  std::vector<ConvexHull3> rep_hulls(static_cast<size_t>(R));
  std::vector<size_t> rep_voxel_cells(static_cast<size_t>(R));
  std::atomic<int> reps_done{0};
  const auto whole_hand = [&] {
    std::vector<Eigen::Vector3d> all_verts;
    for (int r = 0; r < R; ++r) {
      const ConvexHull3& h = rep_hulls[static_cast<size_t>(r)];
      result.hand.hull_replicates_m3.push_back(h.volume_m3);
      result.hand.voxel_replicates_m3.push_back(
          voxel_volume(rep_voxel_cells[static_cast<size_t>(r)], opt.voxel_size_m));
      all_verts.insert(all_verts.end(), h.vertices.begin(), h.vertices.end());
    }
    result.hand.hull_m3 = convex_hull_3d(all_verts).volume_m3;
    // Every block's cells at once (the union of the replicates' unions).
    std::vector<const std::vector<uint64_t>*> vox;
    for (const Block& blk : blocks) vox.push_back(&blk.voxels);
    result.hand.voxel_m3 = voxel_volume(voxel_union_size(vox), opt.voxel_size_m);
  };
  // The schedule: replicate by replicate, every finger's block (so replicate 0's hand hull can
  // start after F blocks); replicate r − 1's hand hull after replicate r's blocks; in the last
  // replicate, finger f's merge `threads` blocks after its own last block (which is then done,
  // not waited for); the last hand hull (the hand's hull of all samples follows it on the same
  // thread) before the last finger merges. Before, every block came first: the merges (a fifth of
  // a one-thread run) then ran at the end, where the second thread idled for ≈ 20 ms of a 105 ms
  // two-thread run.
  enum class Kind { kBlock, kReplicate, kFinger };
  struct Task {
    Kind kind;
    int f, r;
  };
  std::vector<Task> schedule;
  const int lag = std::max(threads, 1);
  for (int r = 0; r < R; ++r) {
    for (int f = 0; f < n_fingers; ++f) {
      schedule.push_back({Kind::kBlock, f, r});
      if (r == R - 1 && f - lag >= 0) schedule.push_back({Kind::kFinger, f - lag, r});
    }
    if (r > 0) schedule.push_back({Kind::kReplicate, -1, r - 1});
  }
  schedule.push_back({Kind::kReplicate, -1, R - 1});
  for (int f = std::max(n_fingers - lag, 0); f < n_fingers; ++f)
    schedule.push_back({Kind::kFinger, f, R - 1});
  parallel_for(static_cast<int>(schedule.size()), threads, [&](int t) {
    const Task& task = schedule[static_cast<size_t>(t)];
    if (task.kind == Kind::kBlock) {
      sample_block(task.f, task.r);
    } else if (task.kind == Kind::kReplicate) {
      const int r = task.r;
      for (int f = 0; f < n_fingers; ++f) wait_for(f * R + r);
      replicate_hand(rep_hulls[static_cast<size_t>(r)], rep_voxel_cells[static_cast<size_t>(r)],
                     blocks, r, R, n_fingers);
      // acq_rel: the last replicate's thread sees every other replicate's slot.
      if (reps_done.fetch_add(1, std::memory_order_acq_rel) + 1 == R) whole_hand();
    } else {
      const int f = task.f;
      for (int r = 0; r < R; ++r) wait_for(f * R + r);
      FingerWorkspace& fw = result.fingers[static_cast<size_t>(f)];
      fw.name = chains[f].name;
      finger_workspace(fw, blocks, f, R, opt);
    }
  });
  result.hand.hull_se_m3 = standard_error(result.hand.hull_replicates_m3);
  result.hand.voxel_se_m3 = standard_error(result.hand.voxel_replicates_m3);
  return result;
}

}  // namespace foldhand::model::inline workspace
