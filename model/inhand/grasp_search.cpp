// Item 1: the grasp search (grasp_search.hpp).
#include "model/inhand/grasp_search.hpp"

#include <ceres/ceres.h>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>

#include "model/grasp/grasp_feasibility.hpp"
#include "model/palm/servo_map.hpp"
#include "model/statics/dorsal_spring.hpp"

namespace foldhand::model::inhand {
namespace {

constexpr double kNoExcursionLimit = 1e30;

// The radius the sphere is placed with through the pads, r − δ_pre: the real sphere then presses
// every pad δ_pre into its skin (index and middle commanded that far past first touch).
double placement_radius(const ContactParams& P, const InHandOptions& opt) {
  return P.r - opt.grasp_preload_m;
}

// A refined tripod with its pads on a great circle of the placement sphere has a circumradius
// equal to ρ up to the refinement's tolerance; up to this much wider it is placed at the
// circumcentre (1 µm: far below the 0.25 mm preload and the pads' size).
constexpr double kCircumradiusSlack = 1e-6;

// Refinement of one grid start towards normal contact (Sec. III.C: "in the initial state … the
// fingertips of all three fingers are in normal contact with the object"): least squares of
//   (o − t_i − ρ n_i)/ρ                      normal contact of every pad, 3 rows a finger
//   w (q − q_mid)/q_half                     mid-range joints and bases (Liégeois), 1 + 4 a finger
//   (T r_j + τ_dorsal,j(θ_j))/τ_scale        the thumb on its free closing path, 4 rows
// over o, β_1..3, θ (3 × kMaxPhalanges, unused joints pinned at 0) and T. ρ = r − δ_pre is the
// radius the sphere is placed with through the pads (search_grasps): refined towards r instead, a
// tripod whose pads lie on a great circle has its pads r from the centre, no sphere of radius
// r − δ_pre passes through them, and exactly the best tripods near a size limit were dropped
// (session 16: 78 mm grasped with 467 placements clearing the palm, 79 mm none). Joint limits are
// parameter bounds. One residual block per finger (parameters o, β_i, θ_i) and one for the thumb's
// path (θ_1, T): each block's Jets carry only its own parameters. Exact normal contact may not
// exist; the pads are then put on the sphere afterwards (Eq. 10) and the candidate judged by the
// criteria of grasp_candidates.
struct PadRefineResidual {
  const FingerModel* finger = nullptr;
  double phi = 0, r = 0, w_mid = 0;  // r: the placement radius ρ

  template <typename T>
  bool operator()(const T* o_, const T* beta, const T* th, T* res) const {
    const FingerChain& c = finger->chain;
    const Vec3<T> o(o_[0], o_[1], o_[2]);
    std::array<T, kMaxDofs> q{};
    for (auto& v : q) v = T(0);
    q[0] = T(phi);
    // At first touch no force loads the compliant bases: they rest at their unloaded angle.
    q[1] = T(std::clamp(finger->beta0, c.base_min, c.base_max));
    for (int k = 0; k < c.n; ++k) q[2 + k] = th[k];
    Vec3<T> t, n;
    pad(c, q.data(), t, n);
    const Vec3<T> e = (o - t - n * T(r)) / T(r);
    for (int j = 0; j < 3; ++j) res[j] = e[j];
    const double bh = 0.5 * (c.base_max - c.base_min);
    res[3] = bh > 0 ? beta[0] - q[1] : T(0);  // β pinned (see above)
    for (int k = 0; k < kMaxPhalanges; ++k) {
      if (k >= c.n) {
        res[4 + k] = th[k];
        continue;
      }
      const double mid = 0.5 * (c.joint_max[k] + c.joint_min[k]);
      const double half = 0.5 * (c.joint_max[k] - c.joint_min[k]);
      res[4 + k] = half > 0 ? T(w_mid) * (th[k] - T(mid)) / T(half) : T(0);
    }
    return true;
  }
};

struct ThumbPathResidual {
  const FingerModel* thumb = nullptr;
  double tau_scale = 1;

  template <typename T>
  bool operator()(const T* th, const T* tension, T* res) const {
    for (int k = 0; k < kMaxPhalanges; ++k) {
      if (k >= thumb->chain.n) {
        res[k] = T(0);
        continue;
      }
      const Phalanx& ph = thumb->finger->phalanges[static_cast<size_t>(k)];
      res[k] = (tension[0] * T(ph.tendon_moment_arm_m) + dorsal_spring_torque(ph.dorsal, th[k])) /
               T(tau_scale / 100.0);  // near-hard: the thumb stays on its path
    }
    return true;
  }
};

// The refinement (PadRefineResidual, ThumbPathResidual) of one grid start `c` with pads t, n.
void refine(const Fingers& fingers, const std::array<double, kF>& phi, const ContactParams& P,
            const InHandOptions& opt, GraspCandidate& c, std::array<Eigen::Vector3d, kF>& t,
            std::array<Eigen::Vector3d, kF>& n) {
  const double rho = placement_radius(P, opt);
  Eigen::Vector3d o = Eigen::Vector3d::Zero();
  for (int i = 0; i < kF; ++i) o += (t[i] + rho * n[i]) / kF;
  std::array<double, kF> beta = c.beta;
  std::array<std::array<double, kMaxPhalanges>, kF> theta{};
  for (int i = 0; i < kF; ++i)
    for (int k = 0; k < fingers[i].chain.n; ++k) theta[i][k] = c.theta[i][k];
  double tension = c.tension;
  double tau_scale = 1e-6;
  for (int k = 0; k < fingers[0].chain.n; ++k)
    tau_scale =
        std::max(tau_scale, std::abs(dorsal_spring_torque(fingers[0].finger->phalanges[k].dorsal,
                                                          fingers[0].chain.joint_max[k])));
  ceres::Problem problem;
  for (int i = 0; i < kF; ++i) {
    auto* fn = new PadRefineResidual;
    fn->finger = &fingers[i];
    fn->phi = phi[i];
    fn->r = rho;
    fn->w_mid = opt.grasp_mid_range_weight;
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<PadRefineResidual, 4 + kMaxPhalanges, 3, 1, kMaxPhalanges>(
            fn),
        nullptr, o.data(), &beta[i], theta[i].data());
    const FingerChain& ch = fingers[i].chain;
    problem.SetParameterLowerBound(&beta[i], 0, ch.base_min);
    problem.SetParameterUpperBound(&beta[i], 0, ch.base_max);
    for (int k = 0; k < ch.n; ++k) {
      problem.SetParameterLowerBound(theta[i].data(), k, ch.joint_min[k]);
      problem.SetParameterUpperBound(theta[i].data(), k, ch.joint_max[k]);
    }
  }
  auto* path = new ThumbPathResidual;
  path->thumb = &fingers[0];
  path->tau_scale = tau_scale;
  problem.AddResidualBlock(
      new ceres::AutoDiffCostFunction<ThumbPathResidual, kMaxPhalanges, kMaxPhalanges, 1>(path),
      nullptr, theta[0].data(), &tension);
  problem.SetParameterLowerBound(&tension, 0, 0.0);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 100;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  ceres::Solver::Summary sum;
  ceres::Solve(so, &problem, &sum);
  for (int i = 0; i < kF; ++i) {
    c.beta[i] = beta[i];
    for (int k = 0; k < fingers[i].chain.n; ++k) c.theta[i][k] = theta[i][k];
    const auto q = joint_vector(fingers[i].chain, phi[i], c.beta[i], c.theta[i]);
    pad(fingers[i].chain, q.data(), t[i], n[i]);
  }
  c.tension = tension;
}

}  // namespace

int sphere_through(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                   double r, Eigen::Vector3d out[2], double slack) {
  const Eigen::Vector3d ab = b - a, ac = c - a, n = ab.cross(ac);
  const double n2 = n.squaredNorm();
  if (!(n2 > 1e-18)) return 0;
  const Eigen::Vector3d cc =
      a + (ac.squaredNorm() * n.cross(ab) + ab.squaredNorm() * ac.cross(n)) / (2 * n2);
  const double rho2 = (cc - a).squaredNorm();
  if (rho2 > r * r) {
    if (!(std::sqrt(rho2) <= r + slack)) return 0;
    out[0] = cc;  // within the slack: the one sphere centred on the circle
    return 1;
  }
  const double h = std::sqrt(r * r - rho2);
  const Eigen::Vector3d nh = n / std::sqrt(n2);
  out[0] = cc + h * nh;
  out[1] = cc - h * nh;
  return 2;
}

namespace {

// Thumb grid: points of its free closing path, evenly spaced in tendon tension between the
// tension that starts to lift the first joint off its stop and the one that closes them all.
struct ThumbGrid {
  std::vector<std::array<double, kMaxPhalanges>> postures;
  std::vector<double> tensions;
  bool springs = false;  // any dorsal spring: the postures lie on the free closing path
};

ThumbGrid thumb_grid(const FingerModel& th, const InHandOptions& opt) {
  ThumbGrid g;
  double t_lo = kNoExcursionLimit, t_hi = 0;
  for (int k = 0; k < th.chain.n; ++k) {
    const Phalanx& ph = th.finger->phalanges[static_cast<size_t>(k)];
    if (!(ph.tendon_moment_arm_m > 0)) continue;
    g.springs = g.springs || ph.dorsal.rate_n_per_m > 0;
    t_lo = std::min(t_lo, std::max(0.0, -dorsal_spring_torque(ph.dorsal, th.chain.joint_min[k])) /
                              ph.tendon_moment_arm_m);
    t_hi = std::max(
        t_hi, -dorsal_spring_torque(ph.dorsal, th.chain.joint_max[k]) / ph.tendon_moment_arm_m);
  }
  const int nt = std::max(2, opt.grasp_grid_thumb);
  for (int j = 1; j <= nt; ++j) {
    const double s = double(j) / (nt + 1);
    if (g.springs && t_hi > t_lo) {
      const double T = t_lo + s * (t_hi - t_lo);
      g.postures.push_back(free_path(th, T));
      g.tensions.push_back(T);
    } else {  // no dorsal springs: any posture is free; spread them over the range
      std::array<double, kMaxPhalanges> q{};
      for (int k = 0; k < th.chain.n; ++k)
        q[k] = th.chain.joint_min[k] + s * (th.chain.joint_max[k] - th.chain.joint_min[k]);
      g.postures.push_back(q);
      g.tensions.push_back(0);
    }
  }
  return g;
}

// Maximum of a function concave on [lo, hi] by golden-section search (`iterations` steps shrink
// the bracket by 0.618 each: 48 steps leave 1e-10 of it).
template <class F>
double golden_argmax(double lo, double hi, const F& f, int iterations = 48) {
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  double a = lo, b = hi, x1 = b - g * (b - a), x2 = a + g * (b - a);
  double f1 = f(x1), f2 = f(x2);
  for (int k = 0; k < iterations; ++k) {
    if (f1 < f2) {
      a = x1, x1 = x2, f1 = f2, x2 = a + g * (b - a), f2 = f(x2);
    } else {
      b = x2, x2 = x1, f2 = f1, x1 = b - g * (b - a), f1 = f(x1);
    }
  }
  return f1 < f2 ? x2 : x1;
}

}  // namespace

bool widest_margin_pair(const std::array<Eigen::Vector3d, kF>& t,
                        const std::array<Eigen::Vector3d, kF>& u, const Eigen::Vector3d& o,
                        double f_set, double mu, double lo, double hi, Eigen::Vector2d& out) {
  double L = 0;
  for (int k = 0; k < kF; ++k) L = std::max(L, (t[k] - o).norm());
  if (!(L > 0)) return false;
  Eigen::Matrix<double, 6, 6> A;
  Eigen::Matrix<double, 6, 3> N;
  for (int k = 0; k < kF; ++k) {
    const Eigen::Vector3d r = t[k] - o;
    Eigen::Vector3d e1, e2;
    grasp::tangent_basis(u[k], e1, e2);
    A.col(2 * k) << e1, r.cross(e1) / L;
    A.col(2 * k + 1) << e2, r.cross(e2) / L;
    N.col(k) << u[k], r.cross(u[k]) / L;
  }
  Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const auto& sv = svd.singularValues();
  if (!(sv(5) > 1e-9 * sv(0))) return false;
  const Eigen::Matrix<double, 6, 3> C = svd.solve(-N);  // τ(f) = C f
  auto margin = [&](double f1, double f2) {
    const Eigen::Vector3d f(f_set, f1, f2);
    const Eigen::Matrix<double, 6, 1> tau = C * f;
    double m = std::numeric_limits<double>::infinity();
    for (int k = 0; k < kF; ++k) m = std::min(m, mu * f[k] - tau.segment<2>(2 * k).norm());
    return m;
  };
  auto best_f2 = [&](double f1) {
    return golden_argmax(lo, hi, [&](double f2) { return margin(f1, f2); });
  };
  const double f1 = golden_argmax(lo, hi, [&](double x) { return margin(x, best_f2(x)); });
  out = Eigen::Vector2d(f1, best_f2(f1));
  return true;
}

namespace {

// Normal forces: the thumb at its setpoint, index and middle the pair of widest friction margin
// (widest_margin_pair), then the least-squares pair that best cancels the thumb and a small grid
// from min_force_share to 3× the setpoint (where the pair does not determine the friction); the
// grasp exists if for one of them friction closes the wrench within the cones (object rows; the
// compliant bases settle in the equilibrium of item 3: with β held at this start their rows
// would over-determine the tangential forces). The grid alone missed balances that need one
// narrow pair (session 16: the best of 37 pairs left 1.10 % of the grip force unbalanced on 65 mm
// placements that balance exactly).
bool balanced_within_cones(const std::array<Eigen::Vector3d, kF>& t,
                           const std::array<Eigen::Vector3d, kF>& u, const Eigen::Vector3d& o,
                           double f_set, const InHandOptions& opt,
                           const grasp::FeasibilityOptions& fo) {
  const double lo = opt.min_force_share * f_set, hi = 3.0 * f_set;
  std::vector<Eigen::Vector2d> pairs;
  Eigen::Vector2d widest;
  if (widest_margin_pair(t, u, o, f_set, fo.friction_mu, lo, hi, widest)) pairs.push_back(widest);
  Eigen::Matrix<double, 3, 2> A;
  A << u[1], u[2];
  Eigen::Vector2d fl = A.colPivHouseholderQr().solve(-f_set * u[0]);
  for (int j = 0; j < 2; ++j) fl[j] = std::max(fl[j], lo);
  pairs.push_back(fl);
  const int ng = 6;
  for (int a = 0; a < ng; ++a)
    for (int b2 = 0; b2 < ng; ++b2)
      pairs.emplace_back(lo + (hi - lo) * a / (ng - 1), lo + (hi - lo) * b2 / (ng - 1));
  for (const Eigen::Vector2d& pr : pairs) {
    std::vector<grasp::LoadedContact> lc(kF);
    for (int i = 0; i < kF; ++i) {
      lc[static_cast<size_t>(i)].position_m = t[i];
      lc[static_cast<size_t>(i)].normal = u[i];
      lc[static_cast<size_t>(i)].normal_force_n = i == 0 ? f_set : pr[i - 1];
    }
    if (grasp::wrench_balance(lc, {}, o, fo).feasible) return true;
  }
  return false;
}

}  // namespace

// The grid, the refinement of each start and the criteria, counted one by one for the report.
GraspSearch search_grasps(const Hand& hand, const Fingers& fingers,
                          const std::array<double, kF>& phi, const ContactParams& P,
                          const InHandOptions& opt) {
  const int si = hand.servo_index(fingers[0].finger->servo);
  double max_excursion = kNoExcursionLimit;
  if (si >= 0 && hand.servos[static_cast<size_t>(si)].travel_rad > 0)
    max_excursion = pulley_tendon_m(
        hand.servos[static_cast<size_t>(si)].travel_rad - opt.thumb_command_margin_deg * kDeg,
        fingers[0].finger->tendon_pulley_radius_m);
  const double cos_pad = std::cos(opt.pad_half_angle_deg * kDeg);
  const double f_set = std::max(1e-3, hand.control.thumb_force_setpoint_n);

  const FingerModel& th = fingers[0];
  const ThumbGrid grid = thumb_grid(th, opt);
  const bool springs = grid.springs;
  const std::vector<std::array<double, kMaxPhalanges>>& thumb_postures = grid.postures;
  const std::vector<double>& thumb_tension = grid.tensions;
  // Index and middle: the same fraction of every joint's range (their servos set the posture).
  std::vector<double> fractions;
  const int nf = std::max(1, opt.grasp_grid_fingers);
  for (int j = 1; j <= nf; ++j) fractions.push_back(0.15 + 0.7 * (j - 1) / std::max(1, nf - 1));
  auto norm2 = [](double v, double lo, double hi) {
    const double half = 0.5 * (hi - lo);
    if (!(half > 0)) return 0.0;
    const double d = (v - 0.5 * (hi + lo)) / half;
    return d * d;
  };
  int n_total = 0, n_reach = 0, n_palm = 0, n_pad = 0, n_servo = 0, n_balance = 0;
  double nearest_cos = -2;  // below any cosine: no placement cleared the palm
  int nearest_finger = -1;
  std::vector<GraspCandidate> out;
  grasp::FeasibilityOptions fo;
  fo.friction_mu = P.mu;
  for (size_t it = 0; it < thumb_postures.size(); ++it)
    for (double fi : fractions)
      for (double fm : fractions) {
        GraspCandidate c;
        c.tension = thumb_tension[it];
        c.theta[0] = thumb_postures[it];
        // Every base starts at its unloaded angle: at first touch nothing loads it yet (a grid of
        // base angles would start the grasp off equilibrium); the equilibrium then settles them.
        for (int i = 0; i < kF; ++i) {
          const FingerChain& ch = fingers[i].chain;
          c.beta[i] = std::clamp(fingers[i].beta0, ch.base_min, ch.base_max);
          if (i == 0) continue;
          const double f = i == 1 ? fi : fm;
          for (int k = 0; k < ch.n; ++k)
            c.theta[i][k] = ch.joint_min[k] + f * (ch.joint_max[k] - ch.joint_min[k]);
        }
        std::array<Eigen::Vector3d, kF> t, n;
        for (int i = 0; i < kF; ++i) {
          const auto q = joint_vector(fingers[i].chain, phi[i], c.beta[i], c.theta[i]);
          pad(fingers[i].chain, q.data(), t[i], n[i]);
        }
        if (opt.grasp_refine) refine(fingers, phi, P, opt, c, t, n);
        if (springs && opt.thumb_on_free_path) {  // exactly on the path the solve follows
          c.theta[0] = free_path(th, c.tension);
          const auto q = joint_vector(th.chain, phi[0], c.beta[0], c.theta[0]);
          pad(th.chain, q.data(), t[0], n[0]);
        }
        Eigen::Vector3d centres[2];
        const int nc =
            sphere_through(t[0], t[1], t[2], placement_radius(P, opt), centres, kCircumradiusSlack);
        n_total += 2;
        for (int s = 0; s < nc; ++s) {
          const Eigen::Vector3d o = centres[s];
          ++n_reach;
          if (o.z() < P.r) continue;  // the sphere must clear the palm plane z = 0
          ++n_palm;
          std::array<Eigen::Vector3d, kF> u;
          bool on_pad = true;
          double facing = 0, worst_cos = 2;
          int worst = 0;
          for (int i = 0; i < kF; ++i) {
            u[i] = (o - t[i]).normalized();  // inward normal at the contact
            const double cf = n[i].dot(u[i]);
            on_pad = on_pad && cf >= cos_pad;
            facing += (1 - cf) * (1 - cf);
            if (cf < worst_cos) worst_cos = cf, worst = i;
          }
          if (worst_cos > nearest_cos) nearest_cos = worst_cos, nearest_finger = worst;
          if (!on_pad) continue;
          ++n_pad;
          double exc = 0;
          for (int k = 0; k < th.chain.n; ++k)
            exc += th.finger->phalanges[static_cast<size_t>(k)].tendon_moment_arm_m * c.theta[0][k];
          if (exc > max_excursion) continue;
          ++n_servo;
          if (!balanced_within_cones(t, u, o, f_set, opt, fo)) continue;
          ++n_balance;
          c.center = o;
          c.score = opt.normal_contact_weight * facing;
          for (int i = 0; i < kF; ++i) {
            const FingerChain& ch = fingers[i].chain;
            c.score += norm2(c.beta[i], ch.base_min, ch.base_max);
            for (int k = 0; k < ch.n; ++k)
              c.score += norm2(c.theta[i][k], ch.joint_min[k], ch.joint_max[k]);
          }
          out.push_back(c);
        }
      }
  std::sort(out.begin(), out.end(),
            [](const GraspCandidate& a, const GraspCandidate& b) { return a.score < b.score; });
  GraspSearch search;
  search.candidates = std::move(out);
  GraspSearchCounts& counts = search.counts;
  counts.placements = n_total;
  counts.touching = n_reach;
  counts.clear_palm = n_palm;
  counts.on_pads = n_pad;
  counts.servo_margin = n_servo;
  counts.balanced = n_balance;
  counts.pad_half_angle_deg = opt.pad_half_angle_deg;
  counts.friction_mu = P.mu;
  if (nearest_finger >= 0) {
    counts.nearest_pad_angle_deg = std::acos(std::clamp(nearest_cos, -1.0, 1.0)) / kDeg;
    counts.nearest_pad_finger = fingers[nearest_finger].chain.name;
  }
  return search;
}

}  // namespace foldhand::model::inhand
