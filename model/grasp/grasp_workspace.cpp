#include "model/grasp/grasp_workspace.hpp"

#include <algorithm>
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
  QualityAccumulator quality;
  uint64_t instances = 0;
};

// Hull vertices only: the hull of a union is the hull of its parts' hull vertices.
void reduce_to_hull(std::vector<Eigen::Vector3d>& pts) {
  if (pts.size() < 64) return;
  const ConvexHull3 h = convex_hull_3d(pts);
  if (!h.degenerate) pts = h.vertices;
}

double hull_volume(const std::vector<Eigen::Vector3d>& pts) {
  return pts.size() >= 4 ? convex_hull_3d(pts).volume_m3 : 0.0;
}

}  // namespace

PalmMode parse_palm_mode(const std::string& s) {
  if (s == "adducted" || s == "U") return PalmMode::kAdducted;
  if (s == "folding" || s == "F") return PalmMode::kFolding;
  throw std::invalid_argument("unknown palm mode '" + s + "' (expected adducted or folding)");
}

const char* palm_mode_name(PalmMode m) {
  return m == PalmMode::kAdducted ? "adducted" : "folding";
}

std::vector<int> parse_finger_list(const std::string& text, const Hand& hand) {
  std::vector<int> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const long v = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || v < 1 || v > static_cast<long>(hand.fingers.size()))
      throw InputError("", 0, "--config",
                       "expected finger numbers 1.." + std::to_string(hand.fingers.size()) +
                           " separated by commas, got '" + text + "'");
    const int idx = static_cast<int>(v - 1);
    if (std::find(out.begin(), out.end(), idx) != out.end())
      throw InputError("", 0, "--config", "finger " + item + " listed twice in '" + text + "'");
    out.push_back(idx);
  }
  if (std::find(out.begin(), out.end(), 0) == out.end())
    throw InputError("", 0, "--config",
                     "a grasp configuration must contain the thumb (finger 1), got '" + text + "'");
  std::sort(out.begin(), out.end());
  return out;
}

GraspResult grasp_analysis(const Hand& hand, const GraspConfiguration& cfg, const GraspOptions& opt,
                           const PalmTable* palm_table) {
  if (opt.replicates < 1 || opt.samples < static_cast<uint64_t>(opt.replicates))
    throw std::invalid_argument("grasp: need at least one sample per replicate");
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
    ContactSet cs;
    for (uint64_t i = 0; i < count; ++i) {
      const double* ui = &u[i * static_cast<uint64_t>(dims)];
      int d = 0;
      const double servo =
          cfg.palm == PalmMode::kFolding ? ui[d++] * interp->max_servo_angle() : 0.0;
      contacts.clear();
      bool every_finger_touches = true;
      for (size_t fi = 0; fi < chains.size(); ++fi) {
        const FingerChain& c = chains[fi];
        const Finger& finger = hand.fingers[static_cast<size_t>(cfg.fingers[fi])];
        double q[kMaxPhalanges + 2];
        q[0] = interp ? interp->frame_angle(c.frame, servo)
                      : closed.frame_angles[static_cast<size_t>(c.frame)];
        q[1] = c.base_min + ui[d++] * (c.base_max - c.base_min);
        for (int k = 0; k < c.n; ++k)
          q[2 + k] = c.joint_min[k] + ui[d++] * (c.joint_max[k] - c.joint_min[k]);
        const FingerPose<double> pose = finger_pose(c, q);
        const FingerStatics st = finger_statics(finger, c, q, pose, opt.tendon_tension_n);
        bool touches = false;
        for (int k = 0; k < c.n; ++k) {
          out.reach_points.push_back(pose.contact[k]);
          if (st.solvable && st.in_contact[k]) {
            contacts.push_back({pose.contact[k], pose.contact_normal[k], st.contact_force[k],
                                static_cast<int>(fi)});
            touches = true;
          }
        }
        every_finger_touches = every_finger_touches && touches;
        // Base joint: mount point and axis in the palm frame at this posture.
        const double a = c.side == 0 ? 0.0 : -double(c.side) * q[0];
        const Eigen::Matrix3d rz =
            Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        bases[fi] = {rz * c.mount_position, rz * c.mount_rotation * c.base_axis, st.base_torque};
      }
      if (!every_finger_touches || contacts.size() < 2) continue;
      Eigen::Vector3d center = Eigen::Vector3d::Zero();
      for (const auto& lc : contacts) center += lc.position_m;
      center /= static_cast<double>(contacts.size());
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
    for (uint64_t k = 0; k < blocks_per_rep; ++k) {
      BlockResult& blk = blocks[static_cast<size_t>(static_cast<uint64_t>(r) * blocks_per_rep + k)];
      gp.insert(gp.end(), blk.grasp_points.begin(), blk.grasp_points.end());
      rp.insert(rp.end(), blk.reach_points.begin(), blk.reach_points.end());
      all.merge(blk.quality);
      res.instances += blk.instances;
    }
    grasp_vox.push_back(voxel_keys(gp, opt.voxel_size_m));
    reach_vox.push_back(voxel_keys(rp, opt.voxel_size_m));
    const double vr = hull_volume(rp);
    res.eta_replicates.push_back(vr > 0 ? hull_volume(gp) / vr : 0.0);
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
