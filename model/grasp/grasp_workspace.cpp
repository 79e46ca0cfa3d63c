#include "model/grasp/grasp_workspace.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "model/geometry/convex_hull_3d.hpp"
#include "model/geometry/voxel_volume.hpp"
#include "model/grasp/grasp_quality.hpp"
#include "model/io/input_error.hpp"
#include "model/kinematics/forward_kinematics.hpp"
#include "model/palm/palm_equilibrium.hpp"
#include "model/palm/palm_interpolator.hpp"
#include "model/statics/finger_statics.hpp"
#include "model/util/parallel_for.hpp"
#include "model/util/standard_error.hpp"

namespace foldhand::model::grasp {
namespace {

struct BlockResult {
  std::vector<Eigen::Vector3d> grasp_points, reach_points;
  std::vector<uint64_t> reach_voxels;  // of every contact candidate, before the hull reduction
  QualityAccumulator quality;
  uint64_t instances = 0;
};

// Akl–Toussaint pre-filter for Quickhull: the extreme points along 26 directions span a polytope
// Q inside the hull H of the set. A point strictly inside Q is strictly inside H, so it is no
// vertex of H and dropping it changes neither H nor its vertices. Q's facets come from a brute
// force over the ≤ 26 extreme points (≤ 2600 triples); the margin keeps points within rounding of
// a facet of Q. Most contact candidates of a block fall inside Q, and Qhull's cost follows the
// points it is given (it was the largest cost of the workspace loop after the wrench balance).
void drop_interior_points(std::vector<Eigen::Vector3d>& pts) {
  std::vector<Eigen::Vector3d> ext;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c) {
        if (a == 0 && b == 0 && c == 0) continue;
        const Eigen::Vector3d d(a, b, c);
        size_t best = 0;
        double bv = d.dot(pts[0]);
        for (size_t i = 1; i < pts.size(); ++i) {
          const double v = d.dot(pts[i]);
          if (v > bv) bv = v, best = i;
        }
        if (std::find(ext.begin(), ext.end(), pts[best]) == ext.end()) ext.push_back(pts[best]);
      }
  double scale = 0;
  for (const auto& p : ext) scale = std::max(scale, (p - ext[0]).norm());
  if (!(scale > 0)) return;
  const double eps = 1e-9 * scale;
  std::vector<std::pair<Eigen::Vector3d, double>> planes;  // outward unit normal, offset
  const size_t m = ext.size();
  for (size_t i = 0; i < m; ++i)
    for (size_t j = i + 1; j < m; ++j)
      for (size_t k = j + 1; k < m; ++k) {
        Eigen::Vector3d nrm = (ext[j] - ext[i]).cross(ext[k] - ext[i]);
        const double len = nrm.norm();
        if (!(len > 1e-6 * scale * scale)) continue;
        nrm /= len;
        bool above = false, below = false;
        for (size_t l = 0; l < m && !(above && below); ++l) {
          const double v = nrm.dot(ext[l] - ext[i]);
          above = above || v > eps;
          below = below || v < -eps;
        }
        if (above && below) continue;  // not a supporting plane
        if (above) nrm = -nrm;
        planes.emplace_back(nrm, nrm.dot(ext[i]));
      }
  if (planes.size() < 4) return;  // Q flat: keep everything
  size_t kept = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    bool inside = true;
    for (const auto& [nrm, off] : planes)
      if (nrm.dot(pts[i]) > off - eps) {
        inside = false;
        break;
      }
    if (!inside) pts[kept++] = pts[i];
  }
  pts.resize(kept);
}

// Hull vertices only: the hull of a union is the hull of its parts' hull vertices.
void reduce_to_hull(std::vector<Eigen::Vector3d>& pts) {
  if (pts.size() < 64) return;
  std::vector<Eigen::Vector3d> candidates = pts;
  drop_interior_points(candidates);
  const ConvexHull3 h = convex_hull_3d(candidates.size() >= 4 ? candidates : pts);
  if (!h.degenerate) pts = h.vertices;
}

double hull_volume(const std::vector<Eigen::Vector3d>& pts) {
  return pts.size() >= 4 ? convex_hull_3d(pts).volume_m3 : 0.0;
}

}  // namespace

GraspResult grasp_analysis(const Hand& hand, const GraspConfiguration& cfg, const GraspOptions& opt,
                           const PalmTable* palm_table) {
  if (opt.replicates < 1 || opt.samples < static_cast<uint64_t>(opt.replicates))
    throw std::invalid_argument("grasp: need at least one sample per replicate");
  if (const std::string why = configuration_not_applicable(cfg, hand); !why.empty())
    throw InputError("", 0, "palm", why);
  if (cfg.fingers.empty()) throw InputError("", 0, "config", "expected at least one finger");
  const int threads = resolve_threads(opt.threads);
  const double mu = opt.friction_mu >= 0 ? opt.friction_mu : hand.contact.friction_mu;
  std::vector<FingerChain> chains;
  for (int f : cfg.fingers) chains.push_back(make_finger_chain(hand, f));
  const PalmGeometry palm = make_palm_geometry(hand);
  const PalmState closed = closed_palm(palm);
  std::unique_ptr<PalmInterpolator> interp;
  if (cfg.palm == PalmMode::kFolding)
    interp = std::make_unique<PalmInterpolator>(
        palm_table ? *palm_table : palm_fold_table(hand, opt.palm_table_rows));
  int dims = cfg.palm == PalmMode::kFolding ? 1 : 0;
  for (const auto& c : chains) dims += c.n + 1;

  const int R = opt.replicates;
  const uint64_t per_rep = opt.samples / static_cast<uint64_t>(R);
  constexpr uint64_t kBlock = 2048;
  const uint64_t blocks_per_rep = (per_rep + kBlock - 1) / kBlock;
  const int n_blocks = static_cast<int>(blocks_per_rep * static_cast<uint64_t>(R));
  std::vector<BlockResult> blocks(static_cast<size_t>(n_blocks));
  FeasibilityOptions fopt;
  fopt.friction_mu = mu;
  fopt.tolerance = opt.feasibility_tolerance;
  fopt.stop_when_certified_infeasible = true;  // only the verdict is used here
  GraspQualityOptions qopt;
  qopt.wrench.mu = mu;

  parallel_for(n_blocks, threads, [&](int b) {
    const int r = static_cast<int>(static_cast<uint64_t>(b) / blocks_per_rep);
    const uint64_t begin = (static_cast<uint64_t>(b) % blocks_per_rep) * kBlock;
    const uint64_t count = std::min(kBlock, per_rep - begin);
    const UnitCubeSampler sampler(opt.sampler, dims, opt.seed, 0x6700u + static_cast<uint64_t>(r));
    std::vector<double> u(count * static_cast<uint64_t>(dims));
    sampler.fill(begin, count, u.data());
    BlockResult& out = blocks[static_cast<size_t>(b)];
    std::vector<LoadedContact> contacts;
    std::vector<BaseJoint> bases(chains.size());
    std::vector<std::array<double, kMaxPhalanges + 2>> qs(chains.size());
    std::vector<FingerPose<double>> poses(chains.size());
    ContactSet cs;
    for (uint64_t i = 0; i < count; ++i) {
      const double* ui = &u[i * static_cast<uint64_t>(dims)];
      int d = 0;
      const double servo =
          cfg.palm == PalmMode::kFolding ? ui[d++] * interp->max_servo_angle() : 0.0;
      contacts.clear();
      // Every finger's contact candidates belong to V_r (Eq. 5) whatever happens next, so the
      // poses come first; the statics and the wrench balance only decide grasp instances.
      for (size_t fi = 0; fi < chains.size(); ++fi) {
        const FingerChain& c = chains[fi];
        double* q = qs[fi].data();
        q[0] = interp ? interp->frame_angle(c.frame, servo)
                      : closed.frame_angles[static_cast<size_t>(c.frame)];
        q[1] = c.base_min + ui[d++] * (c.base_max - c.base_min);
        for (int k = 0; k < c.n; ++k)
          q[2 + k] = c.joint_min[k] + ui[d++] * (c.joint_max[k] - c.joint_min[k]);
        poses[fi] = finger_pose(c, q);
        for (int k = 0; k < c.n; ++k) out.reach_points.push_back(poses[fi].contact[k]);
      }
      // A posture is an instance only if every finger of Ω touches (C_i ≠ 0) and the balance is
      // feasible. A finger's statics depend on that finger alone, so stopping at the first finger
      // without a contact rejects exactly the postures the all-fingers test rejected.
      bool every_finger_touches = true;
      for (size_t fi = 0; fi < chains.size() && every_finger_touches; ++fi) {
        const FingerChain& c = chains[fi];
        const Finger& finger = hand.fingers[static_cast<size_t>(cfg.fingers[fi])];
        const double* q = qs[fi].data();
        const FingerPose<double>& pose = poses[fi];
        const FingerStatics st = finger_statics(finger, c, q, pose, opt.tendon_tension_n);
        bool touches = false;
        for (int k = 0; k < c.n; ++k) {
          if (st.solvable && st.in_contact[k]) {
            contacts.push_back({pose.contact[k], pose.contact_normal[k], st.contact_force[k],
                                static_cast<int>(fi)});
            touches = true;
          }
        }
        every_finger_touches = touches;
        // Base joint: mount point and axis in the palm frame at this posture.
        const double a = c.side == 0 ? 0.0 : -double(c.side) * q[0];
        const Eigen::Matrix3d rz =
            Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        bases[fi] = {rz * c.mount_position, rz * c.mount_rotation * c.base_axis, st.base_torque};
      }
      if (!every_finger_touches || contacts.size() < 2) continue;
      Eigen::Vector3d center = Eigen::Vector3d::Zero();
      double total_normal = 0;  // summed in wrench_balance's order: the same target
      for (const auto& lc : contacts) {
        center += lc.position_m;
        total_normal += lc.normal_force_n;
      }
      center /= static_cast<double>(contacts.size());
      // Necessary condition in closed form (proof in grasp_feasibility.cpp): a residual bound
      // above the target means wrench_balance would reject too. The 1e-9 margin absorbs rounding
      // between the two computations, so no posture wrench_balance accepts is rejected here.
      if (wrench_residual_lower_bound(contacts, bases, center, fopt) >
          fopt.tolerance * total_normal * (1 + 1e-9))
        continue;
      if (!wrench_balance(contacts, bases, center, fopt).feasible) continue;
      ++out.instances;
      cs.clear();
      for (const auto& lc : contacts) {
        cs.push_back({lc.position_m, lc.normal});
        out.grasp_points.push_back(lc.position_m);
      }
      if (opt.compute_epsilon)
        out.quality.add(evaluate_grasp_quality(cs, center, qopt));
      else
        out.quality.add(grasp_matrix_metrics(cs, center));
    }
    // V_r's voxel estimate needs every candidate; only its hull estimate can do with the vertices.
    out.reach_voxels = voxel_keys(out.reach_points, opt.voxel_size_m);
    reduce_to_hull(out.reach_points);
  });

  GraspResult res;
  res.config = cfg;
  res.options = opt;
  res.samples = per_rep * static_cast<uint64_t>(R);
  QualityAccumulator all;
  std::vector<Eigen::Vector3d> grasp_all, reach_all;
  std::vector<std::vector<uint64_t>> grasp_vox, reach_vox;
  for (int r = 0; r < R; ++r) {
    std::vector<Eigen::Vector3d> gp, rp;
    std::vector<std::vector<uint64_t>> rv;
    for (uint64_t k = 0; k < blocks_per_rep; ++k) {
      BlockResult& blk = blocks[static_cast<size_t>(static_cast<uint64_t>(r) * blocks_per_rep + k)];
      gp.insert(gp.end(), blk.grasp_points.begin(), blk.grasp_points.end());
      rp.insert(rp.end(), blk.reach_points.begin(), blk.reach_points.end());
      rv.push_back(std::move(blk.reach_voxels));
      all.merge(blk.quality);
      res.instances += blk.instances;
    }
    grasp_vox.push_back(voxel_keys(gp, opt.voxel_size_m));
    reach_vox.push_back(voxel_union(rv));
    const double vr = hull_volume(rp);
    res.eta_replicates.push_back(vr > 0 ? hull_volume(gp) / vr : 0.0);
    if (opt.keep_points) res.grasp_points.insert(res.grasp_points.end(), gp.begin(), gp.end());
    reduce_to_hull(gp);
    reduce_to_hull(rp);
    grasp_all.insert(grasp_all.end(), gp.begin(), gp.end());
    reach_all.insert(reach_all.end(), rp.begin(), rp.end());
  }
  res.grasp_hull_m3 = hull_volume(grasp_all);
  res.reach_hull_m3 = hull_volume(reach_all);
  res.eta = res.reach_hull_m3 > 0 ? res.grasp_hull_m3 / res.reach_hull_m3 : 0.0;
  // Voxel η uses all contact candidates too; flat sets are thickened, so it is reported beside
  // the hull estimate, not instead of it.
  res.grasp_voxel_m3 = voxel_volume(voxel_union(grasp_vox).size(), opt.voxel_size_m);
  res.reach_voxel_m3 = voxel_volume(voxel_union(reach_vox).size(), opt.voxel_size_m);
  res.eta_voxel = res.reach_voxel_m3 > 0 ? res.grasp_voxel_m3 / res.reach_voxel_m3 : 0.0;
  res.eta_se = standard_error(res.eta_replicates);
  res.quality = all.summary();
  return res;
}

}  // namespace foldhand::model::grasp
