#include "model/grasp/grasp_feasibility.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace foldhand::model::grasp {
namespace {

// Orthonormal tangent basis of a unit normal.
void tangent_basis(const Eigen::Vector3d& n, Eigen::Vector3d& e1, Eigen::Vector3d& e2) {
  const Eigen::Vector3d a =
      std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  e1 = n.cross(a).normalized();
  e2 = n.cross(e1);
}

}  // namespace

Feasibility wrench_balance(const std::vector<LoadedContact>& contacts,
                           const std::vector<BaseJoint>& bases, const Eigen::Vector3d& center,
                           const FeasibilityOptions& opt) {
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
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(rows, 2 * nc);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(rows);
  for (int b = 0; b < static_cast<int>(bases.size()); ++b) w(6 + b) = bases[b].torque_nm * inv_l;
  std::vector<Eigen::Vector3d> e1(nc), e2(nc);
  for (int k = 0; k < nc; ++k) {
    const auto& c = contacts[k];
    tangent_basis(c.normal, e1[k], e2[k]);
    const Eigen::Vector3d r = c.position_m - center;
    const Eigen::Vector3d fn = c.normal_force_n * c.normal;
    w.segment<3>(0) -= fn;
    w.segment<3>(3) -= r.cross(fn) * inv_l;
    for (int d = 0; d < 2; ++d) {
      const Eigen::Vector3d e = d == 0 ? e1[k] : e2[k];
      A.block<3, 1>(0, 2 * k + d) = e;
      A.block<3, 1>(3, 2 * k + d) = r.cross(e) * inv_l;
    }
    if (c.finger >= 0) {
      const auto& bj = bases[static_cast<size_t>(c.finger)];
      const Eigen::Vector3d rb = c.position_m - bj.point_m;
      w(6 + c.finger) -= bj.axis.dot(rb.cross(fn)) * inv_l;
      for (int d = 0; d < 2; ++d)
        A(6 + c.finger, 2 * k + d) = bj.axis.dot(rb.cross(d == 0 ? e1[k] : e2[k])) * inv_l;
    }
  }
  const double target = opt.tolerance * out.total_normal_n;
  auto project = [&](Eigen::VectorXd& v) {
    for (int k = 0; k < nc; ++k) {
      const double cap = opt.friction_mu * std::max(0.0, contacts[k].normal_force_n);
      const double nrm = v.segment<2>(2 * k).norm();
      if (nrm > cap) v.segment<2>(2 * k) *= cap / nrm;
    }
  };
  auto inside_cones = [&](const Eigen::VectorXd& v) {
    for (int k = 0; k < nc; ++k)
      if (v.segment<2>(2 * k).norm() > opt.friction_mu * std::max(0.0, contacts[k].normal_force_n))
        return false;
    return true;
  };
  // The row-space Gram matrix A Aᵀ (at most 6 + fingers square) gives both the step 1/λ_max — the
  // gradient's Lipschitz constant, λ_max(AAᵀ) = λ_max(AᵀA) — and the minimum-norm exact solution
  // t* = Aᵀ(AAᵀ)⁻¹w: when t* already lies in the cones the balance is feasible without iterating.
  const Eigen::MatrixXd aat = A * A.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(aat, Eigen::EigenvaluesOnly);
  const double lip = es.eigenvalues().maxCoeff();
  Eigen::VectorXd t = Eigen::VectorXd::Zero(2 * nc);
  double residual = w.norm();
  int it = 0;
  if (lip > 0 && es.eigenvalues().minCoeff() > 1e-12 * lip) {
    const Eigen::VectorXd t_star = A.transpose() * aat.ldlt().solve(w);
    if (inside_cones(t_star)) {
      t = t_star;
      residual = (A * t - w).norm();
    }
  }
  if (lip > 0 && residual > target) {
    t.setZero();
    Eigen::VectorXd y = t, t_prev = t;
    double momentum = 1;
    double checkpoint = residual;
    constexpr int kCheckEvery = 5, kStallWindow = 25;
    for (; it < opt.max_iterations && residual > target; ++it) {
      t_prev = t;
      t = y - A.transpose() * (A * y - w) / lip;
      project(t);
      const double next = 0.5 * (1 + std::sqrt(1 + 4 * momentum * momentum));
      y = t + ((momentum - 1) / next) * (t - t_prev);
      momentum = next;
      if ((it + 1) % kCheckEvery == 0) residual = (A * t - w).norm();
      // Stalled far above the target: the residual's floor is set by the cones, stop.
      if ((it + 1) % kStallWindow == 0) {
        if (residual > 2 * target && residual > 0.995 * checkpoint) break;
        checkpoint = residual;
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

}  // namespace foldhand::model::grasp
