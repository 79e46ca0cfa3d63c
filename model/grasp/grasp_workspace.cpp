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
#include "model/geometry/hull_prefilter.hpp"
#include "model/geometry/star_interior.hpp"
#include "model/geometry/voxel_volume.hpp"
#include "model/grasp/grasp_instance_quality.hpp"
#include "model/grasp/radix_voxel_keys.hpp"
#include "model/io/input_error.hpp"
#include "model/kinematics/forward_kinematics.hpp"
#include "model/palm/palm_equilibrium.hpp"
#include "model/palm/palm_interpolator.hpp"
#include "model/statics/finger_statics.hpp"
#include "model/util/parallel_for.hpp"
#include "model/util/standard_error.hpp"
#include "model/workspace/sincos_batch.hpp"

namespace foldhand::model::grasp {
namespace {

struct BlockResult {
  std::vector<Eigen::Vector3d> grasp_points, reach_points;
  std::vector<uint64_t> reach_voxels;  // of every contact candidate, before the hull reduction
  std::vector<double> found_u;         // the grasps' unit-cube coordinates (adaptive, refined)
  std::vector<uint32_t>
      found_points_end;  // refined: per grasp, end of its contacts in grasp_points
  QualityAccumulator quality;
  uint64_t instances = 0;
  uint64_t refined_instances = 0;  // grasps of the refined estimator's rounds (P only)
  uint64_t prefilter_rejected = 0, prefilter_false_rejections = 0;
};

// Hull vertices only: the hull of a union is the hull of its parts' hull vertices. Qhull runs on
// the points not certified interior (model/geometry/hull_prefilter.hpp, the workspace's filter):
// the same hull. Returns its volume (0 when flat or under 4 points), so a caller that needs both
// runs Qhull once.
double reduce_to_hull(std::vector<Eigen::Vector3d>& pts) {
  if (pts.size() < 4) return 0.0;
  const bool reduce = pts.size() >= 64;
  const std::vector<Eigen::Vector3d> candidates = reduce ? hull_candidates(pts) : pts;
  const ConvexHull3 h = convex_hull_3d(candidates.size() >= 4 ? candidates : pts);
  if (reduce && !h.degenerate) pts = h.vertices;
  return h.volume_m3;
}

double hull_volume(const std::vector<Eigen::Vector3d>& pts) {
  return pts.size() >= 4 ? convex_hull_3d(pts).volume_m3 : 0.0;
}

}  // namespace

GraspEstimator parse_grasp_estimator(const std::string& name) {
  if (name == "plain") return GraspEstimator::kPlain;
  if (name == "adaptive") return GraspEstimator::kAdaptive;
  if (name == "refined") return GraspEstimator::kRefined;
  throw std::invalid_argument("unknown grasp estimator '" + name +
                              "' (expected plain, adaptive or refined)");
}

const char* grasp_estimator_name(GraspEstimator e) {
  switch (e) {
    case GraspEstimator::kPlain:
      return "plain";
    case GraspEstimator::kAdaptive:
      return "adaptive";
    case GraspEstimator::kRefined:
      return "refined";
  }
  return "plain";
}

namespace {

// The boxes of the adaptive proposal about the grasps found so far (grasp_workspace.hpp).
struct Kernel {
  int dims = 0;
  std::vector<double> lo, hi;  // centre k's box: [lo, hi] per dimension, row k
  std::vector<double> inv_volume;
  size_t size() const { return inv_volume.size(); }
  double box_density(const double* u) const {  // (1/K) Σ_k Box_k(u)
    double sum = 0;
    for (size_t k = 0; k < size(); ++k) {
      const double* l = &lo[k * static_cast<size_t>(dims)];
      const double* h = &hi[k * static_cast<size_t>(dims)];
      bool in = true;
      for (int d = 0; d < dims && in; ++d) in = u[d] >= l[d] && u[d] <= h[d];
      if (in) sum += inv_volume[k];
    }
    return size() ? sum / static_cast<double>(size()) : 0.0;
  }
};

// Centres: every found grasp, or an evenly spaced subset of at most `cap` in the order found
// (blocks in index order, so the kernel does not depend on the thread count).
Kernel make_kernel(const std::vector<double>& found, int dims, double h, int cap) {
  Kernel k;
  k.dims = dims;
  const size_t n = found.size() / static_cast<size_t>(dims);
  const size_t m = std::min(n, static_cast<size_t>(std::max(cap, 1)));
  for (size_t j = 0; j < m; ++j) {
    const size_t src = j * n / m;
    double vol = 1;
    for (int d = 0; d < dims; ++d) {
      const double c = found[src * static_cast<size_t>(dims) + static_cast<size_t>(d)];
      const double l = std::max(0.0, c - h), u = std::min(1.0, c + h);
      k.lo.push_back(l);
      k.hi.push_back(u);
      vol *= u - l;
    }
    k.inv_volume.push_back(1.0 / vol);
  }
  return k;
}

// The sampled postures come in blocks of kBlock, each block one task of parallel_for, so that the
// results do not depend on the thread count.
constexpr uint64_t kBlock = 2048;

void check_grasp_options(const Hand& hand, const GraspConfiguration& cfg, const GraspOptions& opt) {
  if (opt.replicates < 1 || opt.samples < static_cast<uint64_t>(opt.replicates))
    throw std::invalid_argument("grasp: need at least one sample per replicate");
  if (const std::string why = configuration_not_applicable(cfg, hand); !why.empty())
    throw InputError("", 0, "palm", why);
  if (cfg.fingers.empty()) throw InputError("", 0, "config", "expected at least one finger");
  if (opt.estimator == GraspEstimator::kAdaptive &&
      (!(opt.explore_fraction > 0 && opt.explore_fraction <= 1) || !(opt.adaptive_fraction >= 0) ||
       opt.adaptive_rounds < 1 || !(opt.kernel_half_width > 0) ||
       !(opt.defensive_fraction > 0 && opt.defensive_fraction <= 1)))
    throw std::invalid_argument(
        "grasp: adaptive estimator needs explore_fraction in (0, 1], adaptive_fraction >= 0, "
        "adaptive_rounds >= 1, kernel_half_width > 0 and defensive_fraction in (0, 1]");
  if (opt.estimator == GraspEstimator::kRefined &&
      (!(opt.refine_fraction >= 0) || opt.refine_rounds < 1 ||
       !(opt.refine_half_width > 0 && opt.refine_half_width <= 1)))
    throw std::invalid_argument(
        "grasp: refined estimator needs refine_fraction >= 0, refine_rounds >= 1 and "
        "refine_half_width in (0, 1]");
}

// One posture u ∈ [0,1)^dims: its contact candidates go to `reach` (when given, V_r); with `test`
// the statics and the wrench balance decide whether it is a grasp instance, which is then
// recorded in `out`: its contacts always (P), with `counted` also as an instance with importance
// weight `weight(u)` (the refined estimator's rounds add to P only).
class PostureTest {
 public:
  struct Scratch {
    std::vector<LoadedContact> contacts;
    std::vector<BaseJoint> bases;
    std::vector<std::array<double, kMaxPhalanges + 2>> qs;
    std::vector<FingerPose<double>> poses;
    ContactSet cs;
    // pose_batch's postures: q per (posture, finger), the pose angles' sines and cosines per
    // (posture, finger, slot).
    std::vector<std::array<double, kMaxPhalanges + 2>> batch_q;
    std::vector<double> batch_angle, batch_sin, batch_cos;
  };

  // Postures per pose_batch: their trig in one sincos_batch call.
  static constexpr int kPoseBatch = 32;

  PostureTest(const Hand& hand, const GraspConfiguration& cfg, const GraspOptions& opt,
              const PalmTable* palm_table)
      : hand_(hand), cfg_(cfg), opt_(opt), closed_(closed_palm(make_palm_geometry(hand))) {
    const double mu = opt.friction_mu >= 0 ? opt.friction_mu : hand.contact.friction_mu;
    for (int f : cfg.fingers) {
      chains_.push_back(make_finger_chain(hand, f));
      gamma_c_.push_back(dorsal_contact_angles(hand.fingers[static_cast<size_t>(f)]));
    }
    if (cfg.palm == PalmMode::kFolding)
      interp_ = std::make_unique<PalmInterpolator>(
          palm_table ? *palm_table : palm_fold_table(hand, opt.palm_table_rows));
    dims_ = cfg.palm == PalmMode::kFolding ? 1 : 0;
    for (const auto& c : chains_) dims_ += c.n + 1;
    fopt_.friction_mu = mu;
    fopt_.tolerance = opt.feasibility_tolerance;
    fopt_.stop_when_certified_infeasible = true;  // only the verdict is used here
    qopt_.wrench.mu = mu;
  }

  int dims() const { return dims_; }

  Scratch scratch() const {
    Scratch sc;
    const size_t F = chains_.size();
    sc.bases.resize(F);
    sc.qs.resize(F);
    sc.poses.resize(F);
    sc.batch_q.resize(kPoseBatch * F);
    const size_t slots = kPoseBatch * F * static_cast<size_t>(kPoseAngles);
    sc.batch_angle.assign(slots, 0.0);
    sc.batch_sin.resize(slots);
    sc.batch_cos.resize(slots);
    return sc;
  }

  // The joint vectors of the `count` ≤ kPoseBatch postures at u (dims() entries each) and the
  // sines and cosines of their pose angles, in one batch (model/workspace/sincos_batch.hpp); the
  // operator() calls with batched = j then pose posture j from them.
  void pose_batch(Scratch& sc, const double* u, int count) const {
    const size_t F = chains_.size();
    for (int j = 0; j < count; ++j) {
      fill_q(u + static_cast<size_t>(j) * static_cast<size_t>(dims_),
             &sc.batch_q[static_cast<size_t>(j) * F]);
      for (size_t fi = 0; fi < F; ++fi) {
        const size_t row = static_cast<size_t>(j) * F + fi;
        finger_pose_angles(chains_[fi], sc.batch_q[row].data(),
                           &sc.batch_angle[row * static_cast<size_t>(kPoseAngles)]);
      }
    }
    sincos_batch(sc.batch_angle.data(), static_cast<size_t>(count) * F * kPoseAngles,
                 sc.batch_sin.data(), sc.batch_cos.data());
  }

  // batched ≥ 0: posture `batched` of the last pose_batch (ui is then that posture's u).
  template <typename Weight>
  void operator()(Scratch& sc, const double* ui, std::vector<Eigen::Vector3d>* reach, bool test,
                  BlockResult& out, Weight&& weight, bool counted = true, int batched = -1) const {
    if (batched >= 0)
      pose_from_batch(sc, batched, reach);
    else
      pose_fingers(sc, ui, reach);
    if (!test) return;
    Eigen::Vector3d center;
    if (!balanced(sc, center, out)) return;
    for (const auto& lc : sc.contacts) out.grasp_points.push_back(lc.position_m);
    if (opt_.estimator != GraspEstimator::kPlain)
      out.found_u.insert(out.found_u.end(), ui, ui + dims_);
    if (opt_.estimator == GraspEstimator::kRefined)  // boundary_seeds maps hull points to grasps
      out.found_points_end.push_back(static_cast<uint32_t>(out.grasp_points.size()));
    if (!counted) {
      ++out.refined_instances;
      return;
    }
    ++out.instances;
    sc.cs.clear();
    for (const auto& lc : sc.contacts) sc.cs.push_back({lc.position_m, lc.normal});
    const double w = weight(ui);
    if (opt_.compute_epsilon)
      out.quality.add(evaluate_grasp_quality(sc.cs, center, qopt_), w);
    else
      out.quality.add(grasp_matrix_metrics(sc.cs, center), w);
  }

 private:
  // The joint vector of every finger of Ω at u ∈ [0,1)^dims: frame angle from the palm's servo
  // (folding) or the closed palm, base and joints spread over their ranges.
  void fill_q(const double* ui, std::array<double, kMaxPhalanges + 2>* qs) const {
    int d = 0;
    const double servo =
        cfg_.palm == PalmMode::kFolding ? ui[d++] * interp_->max_servo_angle() : 0.0;
    for (size_t fi = 0; fi < chains_.size(); ++fi) {
      const FingerChain& c = chains_[fi];
      double* q = qs[fi].data();
      q[0] = interp_ ? interp_->frame_angle(c.frame, servo)
                     : closed_.frame_angles[static_cast<size_t>(c.frame)];
      q[1] = c.base_min + ui[d++] * (c.base_max - c.base_min);
      for (int k = 0; k < c.n; ++k)
        q[2 + k] = c.joint_min[k] + ui[d++] * (c.joint_max[k] - c.joint_min[k]);
    }
  }

  // Every finger's contact candidates belong to V_r (Eq. 5) whatever happens next, so the poses
  // come first; the statics and the wrench balance only decide grasp instances.
  void pose_fingers(Scratch& sc, const double* ui, std::vector<Eigen::Vector3d>* reach) const {
    fill_q(ui, sc.qs.data());
    for (size_t fi = 0; fi < chains_.size(); ++fi) {
      sc.poses[fi] = finger_pose(chains_[fi], sc.qs[fi].data());
      if (reach)
        for (int k = 0; k < chains_[fi].n; ++k) reach->push_back(sc.poses[fi].contact[k]);
    }
  }

  // The same from pose_batch's trig for its posture j.
  void pose_from_batch(Scratch& sc, int j, std::vector<Eigen::Vector3d>* reach) const {
    const size_t F = chains_.size();
    for (size_t fi = 0; fi < F; ++fi) {
      const size_t row = static_cast<size_t>(j) * F + fi;
      sc.qs[fi] = sc.batch_q[row];
      const size_t at = row * static_cast<size_t>(kPoseAngles);
      finger_pose_from_trig(chains_[fi], &sc.batch_cos[at], &sc.batch_sin[at], sc.poses[fi]);
      if (reach)
        for (int k = 0; k < chains_[fi].n; ++k) reach->push_back(sc.poses[fi].contact[k]);
    }
  }

  // A posture is an instance only if every finger of Ω touches (C_i ≠ 0) and the balance is
  // feasible. A finger's statics depend on that finger alone, so stopping at the first finger
  // without a contact rejects exactly the postures the all-fingers test rejected. `center` is
  // the contacts' centroid.
  bool balanced(Scratch& sc, Eigen::Vector3d& center, BlockResult& out) const {
    sc.contacts.clear();
    bool every_finger_touches = true;
    for (size_t fi = 0; fi < chains_.size() && every_finger_touches; ++fi) {
      const FingerChain& c = chains_[fi];
      const Finger& finger = hand_.fingers[static_cast<size_t>(cfg_.fingers[fi])];
      const double* q = sc.qs[fi].data();
      const FingerPose<double>& pose = sc.poses[fi];
      const FingerStatics st =
          finger_statics(finger, c, q, pose, gamma_c_[fi], opt_.tendon_tension_n);
      bool touches = false;
      for (int k = 0; k < c.n; ++k) {
        if (st.solvable && st.in_contact[k]) {
          sc.contacts.push_back(
              {pose.contact[k], pose.contact_normal[k], st.contact_force[k], static_cast<int>(fi)});
          touches = true;
        }
      }
      every_finger_touches = touches;
      // Base joint: mount point and axis in the palm frame at this posture (finger_pose's).
      sc.bases[fi] = {pose.joint[0], pose.base_axis, st.base_torque};
    }
    if (!every_finger_touches || sc.contacts.size() < 2) return false;
    center = Eigen::Vector3d::Zero();
    double total_normal = 0;  // summed in wrench_balance's order: the same target
    for (const auto& lc : sc.contacts) {
      center += lc.position_m;
      total_normal += lc.normal_force_n;
    }
    center /= static_cast<double>(sc.contacts.size());
    // Necessary condition in closed form (proof in grasp_feasibility.cpp): a residual bound
    // above the target means wrench_balance would reject too. The 1e-9 margin absorbs rounding
    // between the two computations, so no posture wrench_balance accepts is rejected here.
    const double reject_above = fopt_.tolerance * total_normal * (1 + 1e-9);
    if (wrench_residual_lower_bound(sc.contacts, sc.bases, center, fopt_, reject_above) >
        reject_above)
      return false;
    // Second certified filter: a short dual search (grasp_feasibility.hpp) proves most of the
    // remaining postures infeasible without wrench_balance's eigen-decomposition; same margin.
    if (opt_.prefilter_iterations >= 0 &&
        wrench_dual_bound(sc.contacts, sc.bases, center, fopt_, opt_.prefilter_iterations) >
            fopt_.tolerance * total_normal * (1 + 1e-9)) {
      ++out.prefilter_rejected;
      if (opt_.audit_prefilter && wrench_balance(sc.contacts, sc.bases, center, fopt_).feasible)
        ++out.prefilter_false_rejections;
      return false;
    }
    return wrench_balance(sc.contacts, sc.bases, center, fopt_).feasible;
  }

  const Hand& hand_;
  const GraspConfiguration& cfg_;
  const GraspOptions& opt_;
  std::vector<FingerChain> chains_;
  std::vector<DorsalContactAngles> gamma_c_;  // per finger of Ω: constants of its dorsal springs
  PalmState closed_;
  std::unique_ptr<PalmInterpolator> interp_;
  int dims_ = 0;
  FeasibilityOptions fopt_;
  GraspQualityOptions qopt_;
};

// How the samples of a replicate split: `per_rep` postures, of which the first `explore` are
// tested (all of them for the plain estimator), in `blocks` blocks.
struct SampleSplit {
  int replicates = 1;
  uint64_t per_rep = 0, explore = 0, blocks = 0;
};

SampleSplit split_samples(const GraspOptions& opt) {
  SampleSplit s;
  s.replicates = opt.replicates;
  s.per_rep = opt.samples / static_cast<uint64_t>(s.replicates);
  s.explore =
      opt.estimator == GraspEstimator::kAdaptive
          ? std::clamp<uint64_t>(static_cast<uint64_t>(std::ceil(opt.explore_fraction *
                                                                 static_cast<double>(s.per_rep))),
                                 1, s.per_rep)
          : s.per_rep;
  s.blocks = (s.per_rep + kBlock - 1) / kBlock;
  return s;
}

// The uniform postures (Sobol' or random, one stream per replicate), block by block: V_r's
// candidates of every posture, the instances among the tested ones.
//
// Each replicate's block 0 runs first. Its reduced candidates (V_r's hull vertices over that
// block) are points of the replicate and stay in the merge, so a later block's candidates
// certified strictly inside their hull (model/geometry/star_interior.hpp) are inside V_r's hull
// and can go before Qhull: the same hull, Qhull on a fraction of the points. The voxel estimate
// still counts every candidate. The certificate depends on block 0 only, not on the threads.
std::vector<BlockResult> uniform_blocks(const PostureTest& test, const GraspOptions& opt,
                                        const SampleSplit& split, int threads) {
  const int dims = test.dims();
  const int R = split.replicates;
  const auto per_rep = static_cast<int>(split.blocks);
  std::vector<BlockResult> blocks(static_cast<size_t>(R * per_rep));
  const auto unit_weight = [](const double*) { return 1.0; };
  std::vector<std::unique_ptr<StarInterior>> inner(static_cast<size_t>(R));
  const auto run_block = [&](int r, int k) {
    const uint64_t begin = static_cast<uint64_t>(k) * kBlock;
    const uint64_t count = std::min(kBlock, split.per_rep - begin);
    const UnitCubeSampler sampler(opt.sampler, dims, opt.seed, 0x6700u + static_cast<uint64_t>(r));
    std::vector<double> u(count * static_cast<uint64_t>(dims));
    sampler.fill(begin, count, u.data());
    BlockResult& out = blocks[static_cast<size_t>(r * per_rep + k)];
    PostureTest::Scratch sc = test.scratch();
    for (uint64_t i0 = 0; i0 < count; i0 += PostureTest::kPoseBatch) {
      const int m = static_cast<int>(std::min<uint64_t>(PostureTest::kPoseBatch, count - i0));
      test.pose_batch(sc, &u[i0 * static_cast<uint64_t>(dims)], m);
      for (int j = 0; j < m; ++j) {
        const uint64_t i = i0 + static_cast<uint64_t>(j);
        test(sc, &u[i * static_cast<uint64_t>(dims)], &out.reach_points, begin + i < split.explore,
             out, unit_weight, true, j);
      }
    }
    // V_r's voxel estimate needs every candidate; only its hull estimate can do with the vertices.
    if (opt.voxel_estimate) out.reach_voxels = radix_voxel_keys(out.reach_points, opt.voxel_size_m);
    if (const StarInterior* in = inner[static_cast<size_t>(r)].get()) {
      // The cheap first stage, then the certificate on the quarter or so that is left.
      std::vector<Eigen::Vector3d> pts = coarse_hull_candidates(out.reach_points);
      pts.erase(
          std::remove_if(pts.begin(), pts.end(),
                         [in](const Eigen::Vector3d& p) { return in->certified_interior(p); }),
          pts.end());
      out.reach_points = std::move(pts);
    }
    reduce_to_hull(out.reach_points);
  };
  parallel_for(R, threads, [&](int r) {
    run_block(r, 0);
    if (per_rep > 1 && opt.reach_pilot_filter) {
      auto star =
          std::make_unique<StarInterior>(blocks[static_cast<size_t>(r * per_rep)].reach_points);
      if (!star->empty()) inner[static_cast<size_t>(r)] = std::move(star);
    }
  });
  parallel_for(R * (per_rep - 1), threads,
               [&](int i) { run_block(i / (per_rep - 1), 1 + i % (per_rep - 1)); });
  return blocks;
}

// The grasps found so far per replicate, as unit-cube points (the adaptive kernels' centres).
void collect_found(const std::vector<BlockResult>& blocks, uint64_t blocks_per_rep,
                   std::vector<std::vector<double>>& found) {
  for (size_t r = 0; r < found.size(); ++r)
    for (uint64_t k = 0; k < blocks_per_rep; ++k) {
      const auto& f = blocks[r * blocks_per_rep + k].found_u;
      found[r].insert(found[r].end(), f.begin(), f.end());
    }
}

// Adaptive rounds: each draws its postures from the kernel of the grasps found before it in the
// same replicate (a defensive mixture with the uniform density); one extra coordinate picks the
// mixture component. Returns each round's blocks; `tested_per_rep` grows by what they tested.
std::vector<std::vector<BlockResult>> adaptive_rounds(const PostureTest& test,
                                                      const GraspOptions& opt,
                                                      const SampleSplit& split, int threads,
                                                      const std::vector<BlockResult>& uniform,
                                                      uint64_t& tested_per_rep) {
  const int dims = test.dims();
  const int R = split.replicates;
  const uint64_t total = static_cast<uint64_t>(
      std::llround(opt.adaptive_fraction * static_cast<double>(split.per_rep)));
  const uint64_t per_round = (total + static_cast<uint64_t>(opt.adaptive_rounds) - 1) /
                             static_cast<uint64_t>(opt.adaptive_rounds);
  const uint64_t round_blocks = (per_round + kBlock - 1) / kBlock;
  std::vector<std::vector<double>> found(static_cast<size_t>(R));
  collect_found(uniform, split.blocks, found);
  const double alpha = opt.defensive_fraction;
  std::vector<std::vector<BlockResult>> rounds;
  for (int round = 0; round < opt.adaptive_rounds && per_round > 0; ++round) {
    std::vector<Kernel> kernels;
    for (int r = 0; r < R; ++r)
      kernels.push_back(make_kernel(found[static_cast<size_t>(r)], dims, opt.kernel_half_width,
                                    opt.max_kernel_centres));
    std::vector<BlockResult> rb(static_cast<size_t>(round_blocks) * static_cast<size_t>(R));
    parallel_for(static_cast<int>(rb.size()), threads, [&](int b) {
      const int r = static_cast<int>(static_cast<uint64_t>(b) / round_blocks);
      const uint64_t begin = (static_cast<uint64_t>(b) % round_blocks) * kBlock;
      const uint64_t count = std::min(kBlock, per_round - begin);
      const Kernel& kern = kernels[static_cast<size_t>(r)];
      // i.i.d. uniforms, one independent stream per (replicate, round).
      const UnitCubeSampler sampler(
          SamplerKind::kRandom, dims + 1, opt.seed,
          0x6800u + static_cast<uint64_t>(r) * 4096u + static_cast<uint64_t>(round));
      std::vector<double> v(count * static_cast<uint64_t>(dims + 1));
      sampler.fill(begin, count, v.data());
      std::vector<double> x(static_cast<size_t>(dims));
      BlockResult& out = rb[static_cast<size_t>(b)];
      PostureTest::Scratch sc = test.scratch();
      const auto weight = [&](const double* ui) {
        return kern.size() ? 1.0 / (alpha + (1 - alpha) * kern.box_density(ui)) : 1.0;
      };
      for (uint64_t i = 0; i < count; ++i) {
        const double* vi = &v[i * static_cast<uint64_t>(dims + 1)];
        if (kern.size() == 0 || vi[0] < alpha) {
          std::copy(vi + 1, vi + 1 + dims, x.begin());
        } else {
          const size_t k =
              std::min(kern.size() - 1, static_cast<size_t>((vi[0] - alpha) / (1 - alpha) *
                                                            static_cast<double>(kern.size())));
          const double* l = &kern.lo[k * static_cast<size_t>(dims)];
          const double* h = &kern.hi[k * static_cast<size_t>(dims)];
          for (int d = 0; d < dims; ++d)
            x[static_cast<size_t>(d)] = l[d] + vi[1 + d] * (h[d] - l[d]);
        }
        test(sc, x.data(), nullptr, true, out, weight);
      }
    });
    collect_found(rb, round_blocks, found);
    rounds.push_back(std::move(rb));
  }
  tested_per_rep += per_round * static_cast<uint64_t>(rounds.size());
  return rounds;
}

// The refined estimator's seeds in replicate r: the grasps found so far (uniform blocks, then
// earlier rounds) with a contact point among the vertices of the hull of the replicate's grasp
// points, as unit-cube coordinates. Those are the grasps whose neighbourhoods can push P's hull
// outwards; a grasp all of whose contacts are inside the hull cannot move it by a small step as
// much. When the points span no volume every grasp is a seed.
std::vector<double> boundary_seeds(const std::vector<const BlockResult*>& parts, int dims) {
  std::vector<Eigen::Vector3d> pts;
  for (const BlockResult* b : parts)
    pts.insert(pts.end(), b->grasp_points.begin(), b->grasp_points.end());
  std::vector<std::array<double, 3>> vertices;
  if (pts.size() >= 4) {
    const ConvexHull3 h = convex_hull_3d(pts);
    if (!h.degenerate)
      for (const auto& v : h.vertices) vertices.push_back({v.x(), v.y(), v.z()});
  }
  std::sort(vertices.begin(), vertices.end());
  const auto on_hull = [&](const Eigen::Vector3d& p) {
    return std::binary_search(vertices.begin(), vertices.end(),
                              std::array<double, 3>{p.x(), p.y(), p.z()});
  };
  std::vector<double> seeds;
  const auto d = static_cast<size_t>(dims);
  for (const BlockResult* b : parts) {
    uint32_t begin = 0;
    for (size_t g = 0; g < b->found_points_end.size(); ++g) {
      const uint32_t end = b->found_points_end[g];
      bool seed = vertices.empty();
      for (uint32_t i = begin; i < end && !seed; ++i) seed = on_hull(b->grasp_points[i]);
      if (seed)
        seeds.insert(seeds.end(), b->found_u.begin() + static_cast<std::ptrdiff_t>(g * d),
                     b->found_u.begin() + static_cast<std::ptrdiff_t>((g + 1) * d));
      begin = end;
    }
  }
  return seeds;
}

// Refined estimator's rounds (grasp_workspace.hpp): each round tests postures drawn uniformly in
// the box of half-width h about a seed (boundary_seeds of everything before the round), clipped
// to the unit cube. Their grasps join P only (no weights: η needs points of P, not a density).
// Per replicate and round one independent stream, so the result does not depend on the threads.
// A replicate without a grasp yet tests nothing that round. `tested` grows by the tests made.
std::vector<std::vector<BlockResult>> refine_rounds(const PostureTest& test,
                                                    const GraspOptions& opt,
                                                    const SampleSplit& split, int threads,
                                                    const std::vector<BlockResult>& uniform,
                                                    uint64_t& tested) {
  const int dims = test.dims();
  const auto d = static_cast<size_t>(dims);
  const int R = split.replicates;
  const uint64_t total =
      static_cast<uint64_t>(std::llround(opt.refine_fraction * static_cast<double>(split.per_rep)));
  const uint64_t per_round = (total + static_cast<uint64_t>(opt.refine_rounds) - 1) /
                             static_cast<uint64_t>(opt.refine_rounds);
  const uint64_t round_blocks = (per_round + kBlock - 1) / kBlock;
  std::vector<std::vector<BlockResult>> rounds;
  for (int round = 0; round < opt.refine_rounds && per_round > 0; ++round) {
    std::vector<std::vector<double>> seeds(static_cast<size_t>(R));
    parallel_for(R, threads, [&](int r) {
      std::vector<const BlockResult*> parts;
      for (uint64_t k = 0; k < split.blocks; ++k)
        parts.push_back(&uniform[static_cast<size_t>(static_cast<uint64_t>(r) * split.blocks + k)]);
      for (const auto& rb : rounds)
        for (uint64_t k = 0; k < round_blocks; ++k)
          parts.push_back(&rb[static_cast<size_t>(static_cast<uint64_t>(r) * round_blocks + k)]);
      seeds[static_cast<size_t>(r)] = boundary_seeds(parts, dims);
    });
    for (const auto& sd : seeds)
      if (!sd.empty()) tested += per_round;
    std::vector<BlockResult> rb(static_cast<size_t>(round_blocks) * static_cast<size_t>(R));
    parallel_for(static_cast<int>(rb.size()), threads, [&](int b) {
      const int r = static_cast<int>(static_cast<uint64_t>(b) / round_blocks);
      const std::vector<double>& sd = seeds[static_cast<size_t>(r)];
      const size_t n_seeds = sd.size() / d;
      if (n_seeds == 0) return;  // no grasp in this replicate yet: nothing to refine
      const uint64_t begin = (static_cast<uint64_t>(b) % round_blocks) * kBlock;
      const uint64_t count = std::min(kBlock, per_round - begin);
      const UnitCubeSampler sampler(
          SamplerKind::kRandom, dims + 1, opt.seed,
          0x6900u + static_cast<uint64_t>(r) * 4096u + static_cast<uint64_t>(round));
      std::vector<double> v(count * static_cast<uint64_t>(dims + 1));
      sampler.fill(begin, count, v.data());
      std::vector<double> x(d);
      BlockResult& out = rb[static_cast<size_t>(b)];
      PostureTest::Scratch sc = test.scratch();
      const auto no_weight = [](const double*) { return 1.0; };
      const double h = opt.refine_half_width;
      for (uint64_t i = 0; i < count; ++i) {
        const double* vi = &v[i * static_cast<uint64_t>(dims + 1)];
        const size_t k =
            std::min(n_seeds - 1, static_cast<size_t>(vi[0] * static_cast<double>(n_seeds)));
        const double* c = &sd[k * d];
        for (size_t j = 0; j < d; ++j) x[j] = std::clamp(c[j] + h * (2 * vi[1 + j] - 1), 0.0, 1.0);
        test(sc, x.data(), nullptr, true, out, no_weight, /*counted=*/false);
      }
    });
    rounds.push_back(std::move(rb));
  }
  return rounds;
}

void add_counts(const BlockResult& blk, GraspResult& res, QualityAccumulator& all) {
  all.merge(blk.quality);
  res.instances += blk.instances;
  res.prefilter_rejected += blk.prefilter_rejected;
  res.prefilter_false_rejections += blk.prefilter_false_rejections;
  res.refined_instances += blk.refined_instances;
}

// One replicate's points, reduced: its η (hull of its grasp points over hull of its V_r), its
// voxel sets, its grasp points as sampled (when kept) and both point sets cut to hull vertices.
struct ReplicateReduction {
  double eta = 0;
  std::vector<uint64_t> grasp_voxels, reach_voxels;
  std::vector<Eigen::Vector3d> grasp_points;  // all of them, only with keep_points
  std::vector<Eigen::Vector3d> grasp_hull, reach_hull;
};

ReplicateReduction reduce_replicate(std::vector<BlockResult>& blocks,
                                    std::vector<std::vector<BlockResult>>& rounds,
                                    const GraspOptions& opt, const SampleSplit& split, int r) {
  ReplicateReduction out;
  std::vector<Eigen::Vector3d> gp, rp;
  std::vector<std::vector<uint64_t>> rv;
  for (uint64_t k = 0; k < split.blocks; ++k) {
    BlockResult& blk = blocks[static_cast<size_t>(static_cast<uint64_t>(r) * split.blocks + k)];
    gp.insert(gp.end(), blk.grasp_points.begin(), blk.grasp_points.end());
    rp.insert(rp.end(), blk.reach_points.begin(), blk.reach_points.end());
    rv.push_back(std::move(blk.reach_voxels));
  }
  for (auto& rb : rounds) {
    const size_t round_blocks = rb.size() / static_cast<size_t>(split.replicates);
    for (size_t k = 0; k < round_blocks; ++k) {
      const BlockResult& blk = rb[static_cast<size_t>(r) * round_blocks + k];
      gp.insert(gp.end(), blk.grasp_points.begin(), blk.grasp_points.end());
      // A refined grasp's contacts are contact candidates of a tested posture, so they are
      // points of V_r too: with them V_r's estimate still contains P's, and η stays ≤ 1.
      if (opt.estimator == GraspEstimator::kRefined) {
        rp.insert(rp.end(), blk.grasp_points.begin(), blk.grasp_points.end());
        if (opt.voxel_estimate) rv.push_back(voxel_keys(blk.grasp_points, opt.voxel_size_m));
      }
    }
  }
  if (opt.voxel_estimate) {
    out.grasp_voxels = voxel_keys(gp, opt.voxel_size_m);
    out.reach_voxels = voxel_union(rv);
  }
  if (opt.keep_points) out.grasp_points = gp;
  // One Qhull run each for the replicate's volumes and the vertices the merge over replicates
  // takes (it ran twice, once on all points for the volume).
  const double vg = reduce_to_hull(gp), vr = reduce_to_hull(rp);
  out.eta = vr > 0 ? vg / vr : 0.0;
  out.grasp_hull = std::move(gp);
  out.reach_hull = std::move(rp);
  return out;
}

// η per replicate and over all replicates, the voxel estimates beside them, the quality summary
// over every instance. The replicates are reduced in parallel (their hulls are most of the
// serial time left after sampling); everything that sums is merged afterwards in replicate order,
// so the result does not depend on the thread count.
void reduce_blocks(std::vector<BlockResult>& blocks, std::vector<std::vector<BlockResult>>& rounds,
                   const GraspOptions& opt, const SampleSplit& split, int threads,
                   GraspResult& res) {
  QualityAccumulator all;
  for (int r = 0; r < split.replicates; ++r) {
    for (uint64_t k = 0; k < split.blocks; ++k)
      add_counts(blocks[static_cast<size_t>(static_cast<uint64_t>(r) * split.blocks + k)], res,
                 all);
    for (auto& rb : rounds) {
      const size_t round_blocks = rb.size() / static_cast<size_t>(split.replicates);
      for (size_t k = 0; k < round_blocks; ++k)
        add_counts(rb[static_cast<size_t>(r) * round_blocks + k], res, all);
    }
  }
  std::vector<ReplicateReduction> reps(static_cast<size_t>(split.replicates));
  parallel_for(split.replicates, threads, [&](int r) {
    reps[static_cast<size_t>(r)] = reduce_replicate(blocks, rounds, opt, split, r);
  });
  std::vector<Eigen::Vector3d> grasp_all, reach_all;
  std::vector<std::vector<uint64_t>> grasp_vox, reach_vox;
  for (ReplicateReduction& rr : reps) {
    grasp_vox.push_back(std::move(rr.grasp_voxels));
    reach_vox.push_back(std::move(rr.reach_voxels));
    res.eta_replicates.push_back(rr.eta);
    if (opt.keep_points)
      res.grasp_points.insert(res.grasp_points.end(), rr.grasp_points.begin(),
                              rr.grasp_points.end());
    grasp_all.insert(grasp_all.end(), rr.grasp_hull.begin(), rr.grasp_hull.end());
    reach_all.insert(reach_all.end(), rr.reach_hull.begin(), rr.reach_hull.end());
  }
  res.grasp_hull_m3 = hull_volume(grasp_all);
  res.reach_hull_m3 = hull_volume(reach_all);
  res.eta = res.reach_hull_m3 > 0 ? res.grasp_hull_m3 / res.reach_hull_m3 : 0.0;
  // Voxel η uses all contact candidates too; flat sets are thickened, so it is reported beside
  // the hull estimate, not instead of it.
  if (opt.voxel_estimate) {
    res.grasp_voxel_m3 = voxel_volume(voxel_union_size(grasp_vox), opt.voxel_size_m);
    res.reach_voxel_m3 = voxel_volume(voxel_union_size(reach_vox), opt.voxel_size_m);
    res.eta_voxel = res.reach_voxel_m3 > 0 ? res.grasp_voxel_m3 / res.reach_voxel_m3 : 0.0;
  }
  res.eta_se = standard_error(res.eta_replicates);
  res.quality = all.summary();
}

}  // namespace

GraspResult grasp_analysis(const Hand& hand, const GraspConfiguration& cfg, const GraspOptions& opt,
                           const PalmTable* palm_table) {
  check_grasp_options(hand, cfg, opt);
  const int threads = resolve_threads(opt.threads);
  const PostureTest test(hand, cfg, opt, palm_table);
  const SampleSplit split = split_samples(opt);
  std::vector<BlockResult> blocks = uniform_blocks(test, opt, split, threads);
  uint64_t tested_per_rep = split.explore;
  std::vector<std::vector<BlockResult>> rounds;
  if (opt.estimator == GraspEstimator::kAdaptive)
    rounds = adaptive_rounds(test, opt, split, threads, blocks, tested_per_rep);
  uint64_t refined_tested = 0;
  if (opt.estimator == GraspEstimator::kRefined)
    rounds = refine_rounds(test, opt, split, threads, blocks, refined_tested);
  GraspResult res;
  res.config = cfg;
  res.options = opt;
  res.samples = split.per_rep * static_cast<uint64_t>(split.replicates);
  res.tested = tested_per_rep * static_cast<uint64_t>(split.replicates) + refined_tested;
  reduce_blocks(blocks, rounds, opt, split, threads, res);
  return res;
}

}  // namespace foldhand::model::grasp
