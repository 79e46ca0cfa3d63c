#pragma once
// A small, dense nonlinear program solved by Ipopt with exact derivatives from ceres::Jet: the
// user writes the objective and constraints once, templated on the scalar; the gradient and the
// constraint Jacobian come from Jet<double, N>. No finite differences anywhere. The Hessian of the
// Lagrangian is Ipopt's limited-memory BFGS: nested Jets would need every constant of the model
// written for them (ceres::Jet<Jet<…>> has no conversion from double).
//
//   Problem must provide:
//     int num_variables() const;  int num_constraints() const;   (num_variables() ≤ N)
//     template <typename T> void evaluate(const T* x, T* objective, T* constraints) const;
//   and bounds through JetNlpBounds.
#include <ceres/jet.h>

#include <limits>
#include <string>
#include <vector>

namespace foldhand::model::inline solvers {

struct JetNlpBounds {
  std::vector<double> x_lower, x_upper;  // size n
  std::vector<double> g_lower, g_upper;  // size m; ±infinity for none
};

struct JetNlpResult {
  bool success = false;
  std::string status;  // Ipopt's return status, as text
  std::vector<double> x;
  std::vector<double> lambda;            // constraint multipliers (Ipopt sign: L = f + λᵀg)
  std::vector<double> z_lower, z_upper;  // bound multipliers
  double objective = 0;
  int iterations = 0;
};

struct JetNlpOptions {
  double tolerance = 1e-10;
  int max_iterations = 500;
};

// Type-erased evaluation callbacks (implemented by solve_jet_nlp below).
struct JetNlpCallbacks {
  int n = 0, m = 0;
  // values: f, g[m]
  void (*value)(const void* problem, const double* x, double* f, double* g) = nullptr;
  // gradient of f (n), Jacobian of g (m × n, row-major)
  void (*first)(const void* problem, const double* x, double* grad, double* jac) = nullptr;
  const void* problem = nullptr;
};

JetNlpResult solve_jet_nlp_erased(const JetNlpCallbacks& cb, const JetNlpBounds& bounds,
                                  const std::vector<double>& start, const JetNlpOptions& options);

template <int N, typename Problem>
JetNlpResult solve_jet_nlp(const Problem& problem, const JetNlpBounds& bounds,
                           const std::vector<double>& start, const JetNlpOptions& options = {}) {
  using J1 = ceres::Jet<double, N>;
  JetNlpCallbacks cb;
  cb.n = problem.num_variables();
  cb.m = problem.num_constraints();
  cb.problem = &problem;
  cb.value = [](const void* p, const double* x, double* f, double* g) {
    static_cast<const Problem*>(p)->evaluate(x, f, g);
  };
  cb.first = [](const void* p, const double* x, double* grad, double* jac) {
    const auto& pr = *static_cast<const Problem*>(p);
    const int n = pr.num_variables(), m = pr.num_constraints();
    std::vector<J1> xj(static_cast<size_t>(n)), gj(static_cast<size_t>(m));
    for (int i = 0; i < n; ++i) xj[i] = J1(x[i], i);
    J1 fj;
    pr.evaluate(xj.data(), &fj, gj.data());
    for (int i = 0; i < n; ++i) grad[i] = fj.v[i];
    for (int r = 0; r < m; ++r)
      for (int i = 0; i < n; ++i) jac[r * n + i] = gj[r].v[i];
  };
  return solve_jet_nlp_erased(cb, bounds, start, options);
}

inline constexpr double kNoBound = std::numeric_limits<double>::infinity();

}  // namespace foldhand::model::inline solvers
