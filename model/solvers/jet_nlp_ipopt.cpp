// The Ipopt side of solve_jet_nlp_erased (jet_nlp.hpp), built alone as the module
// libfoldhand_ipopt.so: the only code that links Ipopt (and through it MUMPS, METIS, SCOTCH,
// BLAS, LAPACK and gfortran, 15 shared libraries), loaded by jet_nlp.cpp on the first solve, so
// that a command which never solves a program does not load them (issue 18: start-up).
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <exception>

#include "model/solvers/jet_nlp.hpp"
#include "model/solvers/jet_nlp_module.hpp"

namespace foldhand::model::inline solvers {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// Ipopt marks "no bound" with ±1e19 (its nlp_*_bound_inf defaults).
double ipopt_bound(double v) {
  if (v == kNoBound) return 1e19;
  if (v == -kNoBound) return -1e19;
  return v;
}

class DenseTnlp : public Ipopt::TNLP {
 public:
  DenseTnlp(const JetNlpCallbacks& cb, const JetNlpBounds& b, const std::vector<double>& start,
            JetNlpResult& out)
      : cb_(cb),
        bounds_(b),
        start_(start),
        out_(out),
        grad_(static_cast<size_t>(cb.n)),
        jac_(static_cast<size_t>(cb.n * cb.m)) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = cb_.n;
    m = cb_.m;
    nnz_jac = cb_.n * cb_.m;
    nnz_h = 0;  // limited-memory Hessian
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    for (Index i = 0; i < n; ++i) {
      xl[i] = ipopt_bound(bounds_.x_lower[i]);
      xu[i] = ipopt_bound(bounds_.x_upper[i]);
    }
    for (Index i = 0; i < m; ++i) {
      gl[i] = ipopt_bound(bounds_.g_lower[i]);
      gu[i] = ipopt_bound(bounds_.g_upper[i]);
    }
    return true;
  }
  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    for (Index i = 0; i < n; ++i) x[i] = start_[i];
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& f) override {
    std::vector<double> g(static_cast<size_t>(cb_.m));
    cb_.value(cb_.problem, x, &f, g.data());
    return std::isfinite(f);
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    cb_.first(cb_.problem, x, grad_.data(), jac_.data());
    std::copy(grad_.begin(), grad_.begin() + n, grad);
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    double f;
    cb_.value(cb_.problem, x, &f, g);
    for (Index i = 0; i < m; ++i)
      if (!std::isfinite(g[i])) return false;
    return true;
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* row, Index* col,
                  Number* values) override {
    if (values == nullptr) {
      for (Index r = 0; r < m; ++r)
        for (Index c = 0; c < n; ++c) {
          row[r * n + c] = r;
          col[r * n + c] = c;
        }
      return true;
    }
    cb_.first(cb_.problem, x, grad_.data(), jac_.data());
    std::copy(jac_.begin(), jac_.end(), values);
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number* zl,
                         const Number* zu, Index m, const Number*, const Number* lambda, Number obj,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    out_.success = status == Ipopt::SUCCESS || status == Ipopt::STOP_AT_ACCEPTABLE_POINT;
    out_.x.assign(x, x + n);
    out_.z_lower.assign(zl, zl + n);
    out_.z_upper.assign(zu, zu + n);
    out_.lambda.assign(lambda, lambda + m);
    out_.objective = obj;
  }

 private:
  JetNlpCallbacks cb_;
  const JetNlpBounds& bounds_;
  const std::vector<double>& start_;
  JetNlpResult& out_;
  std::vector<double> grad_, jac_;
};

const char* status_text(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    default:
      return "Ipopt_Error";
  }
}

}  // namespace

namespace {

JetNlpResult solve_with_ipopt(const JetNlpCallbacks& cb, const JetNlpBounds& bounds,
                              const std::vector<double>& start, const JetNlpOptions& options) {
  JetNlpResult result;
  Ipopt::SmartPtr<Ipopt::TNLP> nlp = new DenseTnlp(cb, bounds, start, result);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");  // no banner on stdout
  app->Options()->SetNumericValue("tol", options.tolerance);
  app->Options()->SetIntegerValue("max_iter", options.max_iterations);
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  // Start strictly inside the bounds and keep iterates there: the stops are physical.
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    result.status = "Ipopt_Initialize_Failed";
    return result;
  }
  const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(nlp);
  result.status = status_text(st);
  result.success =
      result.success && (st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level);
  if (auto stats = app->Statistics(); Ipopt::IsValid(stats))
    result.iterations = stats->IterationCount();
  return result;
}

}  // namespace

}  // namespace foldhand::model::inline solvers

// The module's entry (jet_nlp_module.hpp): exceptions do not cross it, their text does.
extern "C" int foldhand_jet_nlp_ipopt(const foldhand::model::JetNlpCallbacks* cb,
                                      const foldhand::model::JetNlpBounds* bounds,
                                      const std::vector<double>* start,
                                      const foldhand::model::JetNlpOptions* options,
                                      foldhand::model::JetNlpResult* out, std::string* error) {
  try {
    *out = foldhand::model::solve_with_ipopt(*cb, *bounds, *start, *options);
    return 0;
  } catch (const std::exception& e) {
    *error = e.what();
  } catch (...) {
    *error = "unknown error in Ipopt";
  }
  return 1;
}
