#include "model/grasp/grasp_feasibility.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>
#include <vector>

namespace foldhand::model::grasp {

void tangent_basis(const Eigen::Vector3d& n, Eigen::Vector3d& e1, Eigen::Vector3d& e2) {
  const Eigen::Vector3d a =
      std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  e1 = n.cross(a).normalized();
  e2 = n.cross(e1);
}

namespace {

// The balance A t = w in the tangential forces t = (t_1 in its contact's basis, t_2, …): rows are
// the object's force, its torque / L, and each base joint's torque / L; w collects the base
// torques minus the normal forces' contributions. Written once for wrench_balance and for its
// certified bound (wrench_dual_bound), which must be about the same problem. The tangent bases are
// returned when e1/e2 are given. A and w must be zero on entry.
template <class MatA, class VecW>
void assemble_balance(const std::vector<LoadedContact>& contacts,
                      const std::vector<BaseJoint>& bases, const Eigen::Vector3d& center,
                      double inv_l, MatA& A, VecW& w, Eigen::Vector3d* e1_out,
                      Eigen::Vector3d* e2_out) {
  for (int b = 0; b < static_cast<int>(bases.size()); ++b) w(6 + b) = bases[b].torque_nm * inv_l;
  for (int k = 0; k < static_cast<int>(contacts.size()); ++k) {
    const auto& c = contacts[static_cast<size_t>(k)];
    Eigen::Vector3d e1, e2;
    tangent_basis(c.normal, e1, e2);
    if (e1_out) e1_out[k] = e1;
    if (e2_out) e2_out[k] = e2;
    const Eigen::Vector3d r = c.position_m - center;
    const Eigen::Vector3d fn = c.normal_force_n * c.normal;
    w.template segment<3>(0) -= fn;
    w.template segment<3>(3) -= r.cross(fn) * inv_l;
    for (int d = 0; d < 2; ++d) {
      const Eigen::Vector3d e = d == 0 ? e1 : e2;
      A.template block<3, 1>(0, 2 * k + d) = e;
      A.template block<3, 1>(3, 2 * k + d) = r.cross(e) * inv_l;
    }
    if (c.finger >= 0) {
      const auto& bj = bases[static_cast<size_t>(c.finger)];
      const Eigen::Vector3d rb = c.position_m - bj.point_m;
      w(6 + c.finger) -= bj.axis.dot(rb.cross(fn)) * inv_l;
      for (int d = 0; d < 2; ++d)
        A(6 + c.finger, 2 * k + d) = bj.axis.dot(rb.cross(d == 0 ? e1 : e2)) * inv_l;
    }
  }
}

}  // namespace

// Proof that this bounds wrench_balance's residual from below (so rejecting on it removes only
// postures wrench_balance would reject). For t inside the cones write F_n = f_n n_n + t_n. The
// residual A t − w stacks three blocks of rows: the force rows Σ F_n, the torque rows, and one row
// per base, (Σ_{n ∈ i} a_i · ((c_n − b_i) × F_n) − τ_base,i) / L. Hence
//   ‖A t − w‖² = ‖Σ F_n‖² + ‖Σ (c_n − o) × F_n‖² / L² + Σ_i row_i²
// (1) For any unit d, d · ΣF_n ≤ Σ max_{‖t‖≤μ f_n, t ⊥ n_n} d · (f_n n_n + t) = Σ h_n(d), with
//     h_n(d) = f_n d·n_n + μ f_n ‖d − (d·n_n) n_n‖; so ‖ΣF_n‖ ≥ −d·ΣF_n ≥ −Σ h_n(d). We take d
//     against the net normal force, −Σ f_n n_n / ‖·‖, the direction friction has to cancel.
// (2) a_i · ((c − b_i) × F) = F · m with m = a_i × (c − b_i): over the cone it spans
//     f (n·m) ± μ f ‖m − (n·m) n‖, so row_i is at least the distance of τ_base,i from the sum of
//     these intervals over finger i's contacts, divided by L.
// (3) The torque rows likewise: for a unit d, d · Σ (c_n − o) × F_n = Σ F_n · (d × (c_n − o)),
//     whose smallest value over the cones is Σ lo_n; if it is positive the torque block's norm is
//     at least that divided by L.
// Each bound holds for every t in the cones at once, so their root-sum-square bounds the minimum.
// wrench_balance reports feasible only for a t in the cones (t* is checked with inside_cones,
// FISTA's iterates are projected) whose residual is ≤ tolerance·Σ f_n: bound > that ⇒ infeasible.
double wrench_residual_lower_bound(const std::vector<LoadedContact>& contacts,
                                   const std::vector<BaseJoint>& bases,
                                   const Eigen::Vector3d& center, const FeasibilityOptions& opt,
                                   double stop_above) {
  double L = 0;
  Eigen::Vector3d net = Eigen::Vector3d::Zero();
  for (const auto& c : contacts) {
    L = std::max(L, (c.position_m - center).norm());
    net += c.normal_force_n * c.normal;
  }
  if (contacts.empty() || !(L > 0)) return 0;
  const double mu = opt.friction_mu;
  double force_gap = 0;
  const double net_norm = net.norm();
  if (net_norm > 0) {
    const Eigen::Vector3d d = -net / net_norm;
    double h = 0;
    for (const auto& c : contacts) {
      const double dn = d.dot(c.normal);
      h += c.normal_force_n * dn +
           mu * std::max(0.0, c.normal_force_n) * std::sqrt(std::max(0.0, 1 - dn * dn));
    }
    force_gap = std::max(0.0, -h);
  }
  double sq = force_gap * force_gap;
  const double stop_sq = stop_above * stop_above;
  if (sq > stop_sq) return std::sqrt(sq);
  // (3) Torque rows, as (2) about the object centre: d · Σ r_n × F_n = Σ F_n · (d × r_n), with d
  //     along the net torque of the normal forces, which friction has to cancel.
  Eigen::Vector3d net_torque = Eigen::Vector3d::Zero();
  for (const auto& c : contacts)
    net_torque += (c.position_m - center).cross(c.normal_force_n * c.normal);
  const double torque_norm = net_torque.norm();
  if (torque_norm > 0) {
    const Eigen::Vector3d d = net_torque / torque_norm;
    double lo = 0;
    for (const auto& c : contacts) {
      const Eigen::Vector3d m = d.cross(c.position_m - center);
      const double nm = c.normal.dot(m);
      lo += c.normal_force_n * nm - mu * std::max(0.0, c.normal_force_n) *
                                        std::sqrt(std::max(0.0, m.squaredNorm() - nm * nm));
    }
    const double gap = std::max(0.0, lo) / L;
    sq += gap * gap;
    if (sq > stop_sq) return std::sqrt(sq);
  }
  for (int b = 0; b < static_cast<int>(bases.size()); ++b) {
    const BaseJoint& bj = bases[static_cast<size_t>(b)];
    double lo = 0, hi = 0;
    for (const auto& c : contacts) {
      if (c.finger != b) continue;
      const Eigen::Vector3d m = bj.axis.cross(c.position_m - bj.point_m);
      const double nm = c.normal.dot(m);
      const double spread = mu * std::max(0.0, c.normal_force_n) *
                            std::sqrt(std::max(0.0, m.squaredNorm() - nm * nm));
      lo += c.normal_force_n * nm - spread;
      hi += c.normal_force_n * nm + spread;
    }
    const double gap = std::max({0.0, lo - bj.torque_nm, bj.torque_nm - hi}) / L;
    sq += gap * gap;
  }
  return std::sqrt(sq);
}

namespace {

// wrench_dual_bound on R rows (R ≥ 6 + bases, a compile-time size): A and w padded with zero
// rows, so every vector of the iteration is a fixed-size Eigen vector and A's products are sums
// of fixed-size columns — for these 8–16 × 6–30 problems the generic matrix-vector kernels'
// set-up cost more than the arithmetic. Zero rows change no norm, product or step, so this is the
// unpadded iteration up to the summation order of the products.
template <int R>
double dual_bound_rows(const std::vector<LoadedContact>& contacts,
                       const std::vector<BaseJoint>& bases, const Eigen::Vector3d& center,
                       const FeasibilityOptions& opt, int iterations, double inv_l, double total) {
  constexpr int kMaxCols = 128;
  const int nc = static_cast<int>(contacts.size());
  const int cols = 2 * nc;
  using Mat = Eigen::Matrix<double, R, Eigen::Dynamic, Eigen::ColMajor, R, kMaxCols>;
  using VecR = Eigen::Matrix<double, R, 1>;
  using VecC = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxCols, 1>;
  // A and w exactly as wrench_balance builds them (the bound is about the same problem).
  Mat A = Mat::Zero(R, cols);
  VecR w = VecR::Zero();
  assemble_balance(contacts, bases, center, inv_l, A, w, nullptr, nullptr);
  std::array<double, kMaxCols / 2> cap{};
  for (int k = 0; k < nc; ++k)
    cap[static_cast<size_t>(k)] =
        opt.friction_mu * std::max(0.0, contacts[static_cast<size_t>(k)].normal_force_n);
  const auto times = [&](const VecC& x) {  // A x
    VecR out = VecR::Zero();
    for (int j = 0; j < cols; ++j) out += A.col(j) * x(j);
    return out;
  };
  const double target = opt.tolerance * total;
  double best = 0;
  // Weak-duality bound at λ (any λ ≠ 0 gives a valid bound): (λ·w − Σ cap_k ‖(Aᵀλ)_k‖) / ‖λ‖.
  auto bound = [&](const VecR& lambda) {
    const double ln = lambda.norm();
    if (!(ln > 0)) return 0.0;
    double v = lambda.dot(w);
    for (int k = 0; k < nc; ++k) {
      const double g0 = A.col(2 * k).dot(lambda), g1 = A.col(2 * k + 1).dot(lambda);
      v -= cap[static_cast<size_t>(k)] * std::sqrt(g0 * g0 + g1 * g1);
    }
    return v / ln;
  };
  best = std::max(best, bound(w));
  if (best > target * (1 + 1e-9) || iterations <= 0) return best;
  // Step 1/λ_max(AAᵀ) estimated by power iteration (an estimate suffices, see the header).
  Eigen::Matrix<double, R, R> aat = Eigen::Matrix<double, R, R>::Zero();
  for (int j = 0; j < cols; ++j) aat.noalias() += A.col(j) * A.col(j).transpose();
  const int rows = 6 + static_cast<int>(bases.size());
  VecR v = VecR::Zero();
  v.head(rows).setOnes();
  double lip = 0;
  // Four steps: the estimate only sets FISTA's step, and any step leaves the bound valid. With
  // eight, table1 took 1.7 % more instructions and wrench_balance was reached as often.
  for (int i = 0; i < 4; ++i) {
    VecR next = VecR::Zero();  // aat · v by columns (R×R products go to the gemv kernel)
    for (int j = 0; j < rows; ++j) next += aat.col(j) * v(j);
    lip = next.norm() / v.norm();
    if (!(lip > 0)) return best;
    v = next / next.norm();
  }
  lip *= 1.05;
  VecC t = VecC::Zero(cols), y = t, t_prev = t;
  // A·y from the A·t already formed: y = t + β (t − t_prev) is linear, so A·y = At + β (At −
  // At_prev), one product of A an iteration fewer. Only the iterates' rounding moves, and any λ
  // gives a valid bound, so the verdicts stay certified.
  VecR at = VecR::Zero(), ay = VecR::Zero();
  double momentum = 1;
  for (int it = 0; it < iterations; ++it) {
    t_prev = t;
    const VecR at_prev = at;
    const VecR res_y = ay - w;
    for (int j = 0; j < cols; ++j) t(j) = y(j) - A.col(j).dot(res_y) / lip;
    for (int k = 0; k < nc; ++k) {
      const double nrm = t.segment<2>(2 * k).norm();
      const double c = cap[static_cast<size_t>(k)];
      if (nrm > c) t.segment<2>(2 * k) *= c / nrm;
    }
    const double next = 0.5 * (1 + std::sqrt(1 + 4 * momentum * momentum));
    const double beta = (momentum - 1) / next;
    y = t + beta * (t - t_prev);
    momentum = next;
    at = times(t);
    ay = at + beta * (at - at_prev);
    const VecR res = at - w;
    if (res.norm() <= target) return best;  // a feasible-looking t: leave it to wrench_balance
    best = std::max(best, bound(-res));
    if (best > target * (1 + 1e-9)) return best;
  }
  return best;
}

}  // namespace

double wrench_dual_bound(const std::vector<LoadedContact>& contacts,
                         const std::vector<BaseJoint>& bases, const Eigen::Vector3d& center,
                         const FeasibilityOptions& opt, int iterations) {
  const int nc = static_cast<int>(contacts.size());
  const int rows = 6 + static_cast<int>(bases.size());
  if (nc == 0 || rows > 16 || 2 * nc > 128) return 0;
  double L = 0, total = 0;
  for (const auto& c : contacts) {
    total += c.normal_force_n;
    L = std::max(L, (c.position_m - center).norm());
  }
  if (!(L > 0)) return 0;
  const double inv_l = 1.0 / L;
  if (rows <= 8) return dual_bound_rows<8>(contacts, bases, center, opt, iterations, inv_l, total);
  if (rows <= 12)
    return dual_bound_rows<12>(contacts, bases, center, opt, iterations, inv_l, total);
  return dual_bound_rows<16>(contacts, bases, center, opt, iterations, inv_l, total);
}

namespace {

// wrench_balance on matrices of at most MaxR rows and MaxC columns (Eigen::Dynamic: unbounded),
// so that the problems of the grasp analysis (≤ 16 rows, ≤ 64 contacts) run without a heap
// allocation per product; the same algorithm and the same Eigen operations in both.
template <int MaxR, int MaxC>
Feasibility balance_on(const std::vector<LoadedContact>& contacts,
                       const std::vector<BaseJoint>& bases, const Eigen::Vector3d& center,
                       const FeasibilityOptions& opt) {
  using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, MaxR, MaxC>;
  using MatR = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, MaxR, MaxR>;
  using VecR = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, MaxR, 1>;
  using VecC = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, MaxC, 1>;
  using Tangents = std::conditional_t<
      MaxC == Eigen::Dynamic, std::vector<Eigen::Vector3d>,
      std::array<Eigen::Vector3d, static_cast<size_t>(MaxC == Eigen::Dynamic ? 1 : MaxC / 2)>>;
  Feasibility out;
  const int nc = static_cast<int>(contacts.size());
  const int rows = 6 + static_cast<int>(bases.size());
  double L = 0;
  for (const auto& c : contacts) {
    out.total_normal_n += c.normal_force_n;
    L = std::max(L, (c.position_m - center).norm());
  }
  if (nc == 0 || !(L > 0)) return out;
  const double inv_l = 1.0 / L;

  // residual(t) = A t − w with t = (t_1 in basis, t_2, …); w collects minus the normal forces'
  // contributions.
  Mat A = Mat::Zero(rows, 2 * nc);
  VecR w = VecR::Zero(rows);
  Tangents e1{}, e2{};
  if constexpr (MaxC == Eigen::Dynamic) {
    e1.resize(static_cast<size_t>(nc));
    e2.resize(static_cast<size_t>(nc));
  }
  assemble_balance(contacts, bases, center, inv_l, A, w, e1.data(), e2.data());
  const double target = opt.tolerance * out.total_normal_n;
  auto project = [&](VecC& v) {
    for (int k = 0; k < nc; ++k) {
      const double cap = opt.friction_mu * std::max(0.0, contacts[k].normal_force_n);
      const double nrm = v.template segment<2>(2 * k).norm();
      if (nrm > cap) v.template segment<2>(2 * k) *= cap / nrm;
    }
  };
  auto inside_cones = [&](const VecC& v) {
    for (int k = 0; k < nc; ++k)
      if (v.template segment<2>(2 * k).norm() >
          opt.friction_mu * std::max(0.0, contacts[k].normal_force_n))
        return false;
    return true;
  };
  // The row-space Gram matrix A Aᵀ (at most 6 + fingers square) gives both the step 1/λ_max — the
  // gradient's Lipschitz constant, λ_max(AAᵀ) = λ_max(AᵀA) — and the minimum-norm exact solution
  // t* = Aᵀ(AAᵀ)⁻¹w: when t* already lies in the cones the balance is feasible without iterating.
  const MatR aat = A * A.transpose();
  const Eigen::SelfAdjointEigenSolver<MatR> es(aat, Eigen::EigenvaluesOnly);
  const double lip = es.eigenvalues().maxCoeff();
  VecC t = VecC::Zero(2 * nc);
  double residual = w.norm();
  int it = 0;
  if (lip > 0 && es.eigenvalues().minCoeff() > 1e-12 * lip) {
    const VecC t_star = A.transpose() * aat.ldlt().solve(w);
    if (inside_cones(t_star)) {
      t = t_star;
      residual = (A * t - w).norm();
    }
  }
  // Weak duality: for any λ ≠ 0 and any t in the cones,
  //   ‖A t − w‖ ≥ λ·(w − A t)/‖λ‖ ≥ (λ·w − Σ_k μ f_k ‖(Aᵀλ)_k‖)/‖λ‖,
  // since (Aᵀλ)_k · t_k ≤ μ f_k ‖(Aᵀλ)_k‖ in cone k. With λ = w − A t at FISTA's iterates the bound
  // tends to the minimum residual, so a hopeless balance is proved hopeless within a few steps
  // instead of running to the stall stop. When the bound exceeds the target (with a 1e-9 margin
  // for rounding) the verdict "infeasible" is already final: stopping changes no verdict.
  VecC g(2 * nc);
  auto certified = [&](const VecR& lambda) {
    if (!opt.stop_when_certified_infeasible) return false;
    const double ln = lambda.norm();
    if (!(ln > 0)) return false;
    g.noalias() = A.transpose() * lambda;
    double bound = lambda.dot(w);
    for (int k = 0; k < nc; ++k)
      bound -= opt.friction_mu * std::max(0.0, contacts[k].normal_force_n) *
               g.template segment<2>(2 * k).norm();
    return bound / ln > target * (1 + 1e-9);
  };
  if (lip > 0 && residual > target) {
    t.setZero();
    VecC y = t, t_prev = t;
    VecR r(rows), lambda(rows);
    double momentum = 1;
    double checkpoint = residual;
    constexpr int kCheckEvery = 5, kStallWindow = 25;
    if (certified(w)) {  // t = 0: λ = w
      out.certified_infeasible = true;
    } else {
      for (; it < opt.max_iterations && residual > target; ++it) {
        t_prev = t;
        t = y - A.transpose() * (A * y - w) / lip;
        project(t);
        const double next = 0.5 * (1 + std::sqrt(1 + 4 * momentum * momentum));
        y = t + ((momentum - 1) / next) * (t - t_prev);
        momentum = next;
        if ((it + 1) % kCheckEvery == 0) {
          r.noalias() = A * t;
          r -= w;
          residual = r.norm();
          lambda = -r;
          if (residual > target && certified(lambda)) {
            out.certified_infeasible = true;
            ++it;
            break;
          }
        }
        // Stalled far above the target: the residual's floor is set by the cones, stop.
        if ((it + 1) % kStallWindow == 0) {
          if (residual > 2 * target && residual > 0.995 * checkpoint) break;
          checkpoint = residual;
        }
      }
    }
    residual = (A * t - w).norm();
  }
  out.iterations = it;
  out.residual_n = residual;
  out.feasible = residual <= target;
  out.tangential_n.resize(static_cast<size_t>(nc));
  for (int k = 0; k < nc; ++k) out.tangential_n[k] = t(2 * k) * e1[k] + t(2 * k + 1) * e2[k];
  return out;
}

}  // namespace

Feasibility wrench_balance(const std::vector<LoadedContact>& contacts,
                           const std::vector<BaseJoint>& bases, const Eigen::Vector3d& center,
                           const FeasibilityOptions& opt) {
  if (6 + bases.size() <= 16 && 2 * contacts.size() <= 128)
    return balance_on<16, 128>(contacts, bases, center, opt);
  return balance_on<Eigen::Dynamic, Eigen::Dynamic>(contacts, bases, center, opt);
}

}  // namespace foldhand::model::grasp
