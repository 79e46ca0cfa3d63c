#include "model/palm/palm_solver.hpp"

#include <ceres/jet.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace foldhand::model::inline palm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Moving-variable index of every frame (−1 for a fixed frame).
std::array<int, 64> variable_index(const PalmGeometry& g) {
  std::array<int, 64> var;
  var.fill(-1);
  for (size_t i = 0; i < g.moving.size(); ++i) var[static_cast<size_t>(g.moving[i])] = int(i);
  return var;
}

// Values and first derivatives of E and every L_t by Jets through palm_geometry.hpp.
struct PalmFirstOrder {
  double energy = 0;
  PalmVec grad;
  std::array<double, kPalmSolverMaxTendons> length{};
  std::array<PalmVec, kPalmSolverMaxTendons> length_grad;
};

void evaluate_first_order(const PalmGeometry& g, const PalmVec& x, PalmFirstOrder& out) {
  using J = ceres::Jet<double, kPalmSolverMaxFrames>;
  const int n = static_cast<int>(g.moving.size());
  std::array<J, 64> phi;
  for (size_t j = 0; j < g.frames.size(); ++j) phi[j] = J(0.0);
  for (int i = 0; i < n; ++i)
    phi[static_cast<size_t>(g.moving[static_cast<size_t>(i)])] = J(x[i], i);
  const J e = palm_spring_energy(g, phi.data());
  out.energy = e.a;
  out.grad = e.v.head(n);
  for (size_t t = 0; t < g.tendons.size(); ++t) {
    const J l = tendon_length(g, static_cast<int>(t), phi.data());
    out.length[t] = l.a;
    out.length_grad[t] = l.v.head(n);
  }
}

// The same values in double (the line search needs no derivatives).
double merit_terms(const PalmGeometry& g, const PalmVec& x, const std::vector<double>& budget,
                   double rho) {
  std::array<double, 64> phi{};
  for (size_t i = 0; i < g.moving.size(); ++i)
    phi[static_cast<size_t>(g.moving[i])] = x[static_cast<int>(i)];
  double m = palm_spring_energy(g, phi.data());
  for (size_t t = 0; t < g.tendons.size(); ++t)
    m += rho * std::max(0.0, tendon_length(g, static_cast<int>(t), phi.data()) - budget[t]);
  return m;
}

}  // namespace

PalmMat palm_energy_hessian(const PalmGeometry& g) {
  const auto var = variable_index(g);
  const int n = static_cast<int>(g.moving.size());
  PalmMat h = PalmMat::Zero(n, n);
  for (const auto& s : g.springs) {
    const int o = var[static_cast<size_t>(s.outer)], i = var[static_cast<size_t>(s.inner)];
    if (o >= 0) h(o, o) += s.rate;
    if (i >= 0) h(i, i) += s.rate;
    if (o >= 0 && i >= 0) {
      h(o, i) -= s.rate;
      h(i, o) -= s.rate;
    }
  }
  return h;
}

PalmMat tendon_length_hessian(const PalmGeometry& g, int t, const double* phi) {
  const auto var = variable_index(g);
  const int n = static_cast<int>(g.moving.size());
  PalmMat h = PalmMat::Zero(n, n);
  const auto& route = g.tendons[static_cast<size_t>(t)].route;
  // First and second derivative of hole j's position with respect to its frame angle.
  auto tangent = [&](int j, Eigen::Vector3d& d1, Eigen::Vector3d& d2) {
    const auto& f = g.frames[static_cast<size_t>(j)];
    const double sigma = f.side * (f.hole_angle + phi[j]);
    d1 = Eigen::Vector3d(f.side * g.l1 * std::cos(sigma), -f.side * g.l1 * std::sin(sigma), 0);
    d2 = Eigen::Vector3d(-g.l1 * std::sin(sigma), -g.l1 * std::cos(sigma), 0);
  };
  for (size_t k = 1; k < route.size(); ++k) {
    const int a = route[k - 1], b = route[k];
    const Eigen::Vector3d delta = hole_position(g, b, phi[b]) - hole_position(g, a, phi[a]);
    const double len = delta.norm();
    if (len <= 0) continue;  // coincident holes: no direction (never in a valid palm, d > 0)
    const Eigen::Vector3d u = delta / len;
    const Eigen::Matrix3d proj = (Eigen::Matrix3d::Identity() - u * u.transpose()) / len;
    const int va = var[static_cast<size_t>(a)], vb = var[static_cast<size_t>(b)];
    Eigen::Vector3d a1, a2, b1, b2;
    if (va >= 0) {
      tangent(a, a1, a2);
      h(va, va) += a1.dot(proj * a1) - u.dot(a2);
    }
    if (vb >= 0) {
      tangent(b, b1, b2);
      h(vb, vb) += b1.dot(proj * b1) + u.dot(b2);
    }
    if (va >= 0 && vb >= 0) {
      const double c = -a1.dot(proj * b1);
      h(va, vb) += c;
      h(vb, va) += c;
    }
  }
  return h;
}

bool solve_dense_qp(const PalmMat& G, const PalmVec& a, const QpConstraints& C, const QpRowVec& b,
                    PalmVec& x, QpRowVec& u) {
  const int n = static_cast<int>(G.rows()), m = static_cast<int>(C.cols());
  Eigen::LLT<PalmMat> llt(G);
  if (llt.info() != Eigen::Success) return false;
  const PalmMat ginv = llt.solve(PalmMat::Identity(n, n));
  x = -ginv * a;  // the unconstrained minimum
  u = QpRowVec::Zero(m);
  std::array<int, kPalmSolverMaxFrames> active{};  // indices into C, at most n (independent)
  std::array<double, kPalmSolverMaxFrames> ua{};   // their multipliers
  std::array<bool, kPalmSolverMaxRows> is_active{};
  int na = 0;
  std::array<double, kPalmSolverMaxRows> norm{};
  for (int i = 0; i < m; ++i) norm[static_cast<size_t>(i)] = std::max(C.col(i).norm(), 1e-300);
  // A constraint counts as violated beyond 1e-13 in x (rad for the palm): rounding of the
  // constraint values is ~1e-16 m over ~1e-2 m/rad gradients.
  constexpr double kViolation = 1e-13;
  for (int outer = 0; outer < 4 * (m + n) + 8; ++outer) {
    int p = -1;
    double worst = -kViolation;
    for (int i = 0; i < m; ++i) {
      if (is_active[static_cast<size_t>(i)]) continue;
      const double s = (C.col(i).dot(x) - b[i]) / norm[static_cast<size_t>(i)];
      if (s < worst) {
        worst = s;
        p = i;
      }
    }
    if (p < 0) {
      for (int k = 0; k < na; ++k) u[active[static_cast<size_t>(k)]] = ua[static_cast<size_t>(k)];
      return true;
    }
    const PalmVec np = C.col(p);
    double up = 0;
    for (int inner = 0; inner < 4 * n + 8; ++inner) {
      // Step directions with the active set: z in the primal space (n_p projected onto the
      // null space of the active normals in the G⁻¹ metric), r in the dual (−∂u_A/∂t).
      PalmVec z = ginv * np;
      Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kPalmSolverMaxFrames, 1> r(na);
      if (na > 0) {
        PalmMat gn(n, na);
        for (int k = 0; k < na; ++k) gn.col(k) = ginv * C.col(active[static_cast<size_t>(k)]);
        PalmMat nt_gn(na, na);
        for (int k = 0; k < na; ++k)
          for (int l = 0; l < na; ++l)
            nt_gn(k, l) = C.col(active[static_cast<size_t>(k)]).dot(gn.col(l));
        const Eigen::LLT<PalmMat> m_llt(nt_gn);
        if (m_llt.info() != Eigen::Success) return false;
        r = m_llt.solve(gn.transpose() * np);
        z -= gn * r;
      }
      double t1 = kInf;
      int drop = -1;
      for (int k = 0; k < na; ++k) {
        if (r[k] > 0) {
          const double tk = ua[static_cast<size_t>(k)] / r[k];
          if (tk < t1) {
            t1 = tk;
            drop = k;
          }
        }
      }
      const double zn = z.dot(np);
      const bool dependent = zn <= 1e-12 * np.dot(ginv * np);
      const double sp = np.dot(x) - b[p];
      const double t2 = dependent ? kInf : -sp / zn;
      const double t = std::min(t1, t2);
      if (t == kInf) return false;  // infeasible
      if (!dependent) x += t * z;
      for (int k = 0; k < na; ++k) ua[static_cast<size_t>(k)] -= t * r[k];
      up += t;
      if (t2 <= t1) {
        active[static_cast<size_t>(na)] = p;
        ua[static_cast<size_t>(na)] = up;
        is_active[static_cast<size_t>(p)] = true;
        ++na;
        break;
      }
      // Partial step: the constraint whose multiplier reached zero leaves the active set.
      is_active[static_cast<size_t>(active[static_cast<size_t>(drop)])] = false;
      for (int k = drop; k + 1 < na; ++k) {
        active[static_cast<size_t>(k)] = active[static_cast<size_t>(k + 1)];
        ua[static_cast<size_t>(k)] = ua[static_cast<size_t>(k + 1)];
      }
      --na;
      if (inner + 1 == 4 * n + 8) return false;
    }
  }
  return false;
}

PalmSqpResult solve_palm_sqp(const PalmGeometry& g, const std::vector<double>& budget,
                             const std::vector<double>& x0) {
  PalmSqpResult res;
  const int n = static_cast<int>(g.moving.size());
  const int nt = static_cast<int>(g.tendons.size());
  if (n == 0 || n > kPalmSolverMaxFrames || nt > kPalmSolverMaxTendons || g.frames.size() > 64)
    return res;
  PalmVec lo(n), hi(n), x(n);
  for (int i = 0; i < n; ++i) {
    const auto& f = g.frames[static_cast<size_t>(g.moving[static_cast<size_t>(i)])];
    lo[i] = f.min;
    hi[i] = f.max;
    x[i] = std::clamp(x0[static_cast<size_t>(i)], f.min, f.max);
  }
  const PalmMat hess_e = palm_energy_hessian(g);
  std::array<double, kPalmSolverMaxTendons> lambda{};
  double rho = 0;
  PalmFirstOrder fo;
  std::array<double, 64> phi{};
  const int rows = nt + 2 * n;
  QpConstraints C = QpConstraints::Zero(n, rows);
  QpRowVec b(rows), u(rows);
  for (int i = 0; i < n; ++i) {
    C(i, nt + 2 * i) = 1;       //  d_i ≥ lo_i − x_i
    C(i, nt + 2 * i + 1) = -1;  // −d_i ≥ x_i − hi_i
  }
  constexpr int kMaxIterations = 100;
  for (int it = 0; it < kMaxIterations; ++it) {
    res.iterations = it + 1;
    evaluate_first_order(g, x, fo);
    for (int i = 0; i < n; ++i) phi[static_cast<size_t>(g.moving[static_cast<size_t>(i)])] = x[i];
    PalmMat w = hess_e;
    for (int t = 0; t < nt; ++t) {
      if (lambda[static_cast<size_t>(t)] > 0)
        w += lambda[static_cast<size_t>(t)] * tendon_length_hessian(g, t, phi.data());
      C.col(t) = -fo.length_grad[static_cast<size_t>(t)];
      b[t] = fo.length[static_cast<size_t>(t)] - budget[static_cast<size_t>(t)];
    }
    for (int i = 0; i < n; ++i) {
      b[nt + 2 * i] = lo[i] - x[i];
      b[nt + 2 * i + 1] = x[i] - hi[i];
    }
    // The tendons' curvature can make W indefinite far from the solution (long chords); shift it
    // until it is positive definite (the spring matrix alone always is: every moving frame is
    // sprung to the fixed one). At the solutions met so far no shift is needed.
    double shift = 0;
    PalmVec d;
    bool ok = false;
    for (int attempt = 0; attempt < 30 && !ok; ++attempt) {
      PalmMat ws = w;
      if (shift > 0) ws.diagonal().array() += shift;
      ok = solve_dense_qp(ws, fo.grad, C, b, d, u);
      if (!ok) {
        if (Eigen::LLT<PalmMat>(ws).info() == Eigen::Success) return res;  // infeasible QP
        shift = shift == 0 ? 1e-6 * std::max(hess_e.diagonal().maxCoeff(), 1e-12) : 4 * shift;
      }
    }
    if (!ok) return res;
    double lmax = 0;
    for (int t = 0; t < nt; ++t) lmax = std::max(lmax, u[t]);
    const double step = d.lpNorm<Eigen::Infinity>();
    // ℓ1 merit E + ρ Σ max(0, L_t − B_t), ρ above every tension so that the QP step descends.
    rho = std::max(rho, 2 * lmax + 1e-9);
    double alpha = 1;
    if (step > 1e-6) {
      double viol = 0;
      for (int t = 0; t < nt; ++t) viol += std::max(0.0, b[t]);
      const double m0 = fo.energy + rho * viol;
      const double slope = fo.grad.dot(d) - rho * viol;
      while (alpha > 1e-8 && merit_terms(g, x + alpha * d, budget, rho) > m0 + 1e-4 * alpha * slope)
        alpha *= 0.5;
    }
    x += alpha * d;
    for (int i = 0; i < n; ++i) x[i] = std::clamp(x[i], lo[i], hi[i]);
    for (int t = 0; t < nt; ++t)
      lambda[static_cast<size_t>(t)] += alpha * (u[t] - lambda[static_cast<size_t>(t)]);
    // Quadratic convergence: once a full step is below 1e-13 rad the next would be rounding.
    if (alpha == 1 && step <= 1e-13) {
      res.converged = true;
      break;
    }
  }
  if (!res.converged) return res;
  res.x.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    // Snap the last ulps onto a stop the QP held it on.
    double v = x[i];
    if (v - lo[i] < 1e-14) v = lo[i];
    if (hi[i] - v < 1e-14) v = hi[i];
    res.x[static_cast<size_t>(i)] = v;
  }
  res.lambda.assign(lambda.begin(), lambda.begin() + nt);
  return res;
}

}  // namespace foldhand::model::inline palm
