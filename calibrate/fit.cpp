#include "calibrate/fit.hpp"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>

#include "calibrate/preprocess.hpp"
#include "model/io/input_error.hpp"
#include "model/io/text_format.hpp"

namespace foldhand::calibrate {

std::string loss_name(LossKind k) {
  switch (k) {
    case LossKind::kNone:
      return "none";
    case LossKind::kHuber:
      return "huber";
    case LossKind::kCauchy:
      return "cauchy";
  }
  return "?";
}

LossKind loss_from_name(const std::string& s) {
  if (s == "none") return LossKind::kNone;
  if (s == "huber") return LossKind::kHuber;
  if (s == "cauchy") return LossKind::kCauchy;
  throw std::invalid_argument("unknown loss '" + s + "' (expected none, huber or cauchy)");
}

namespace {

// √ρ residual: sign(r)·√ρ(r²) with ρ as Ceres defines HuberLoss(a) / CauchyLoss(a), so that
// Σ r̃² = Σ ρ(r²) — the robust objective itself, written as a sum of squares.
template <typename T>
T sqrt_rho_residual(LossKind k, double a, const T& r) {
  using std::abs;
  using std::log;
  using std::sqrt;
  if (k == LossKind::kNone) return r;
  const T ar = abs(r);
  const T sign = r < T(0.0) ? T(-1.0) : T(1.0);
  if (k == LossKind::kHuber) {
    if (ar <= T(a)) return r;
    return sign * sqrt(T(2.0 * a) * ar - T(a * a));
  }
  // Cauchy: ρ(s) = a²·log(1 + s/a²); near 0 the series keeps the derivative finite.
  const T x = (r * r) / T(a * a);
  if (x < T(1e-8)) return r * (T(1.0) - x / T(4.0));
  return sign * T(a) * sqrt(log(T(1.0) + x));
}

// Residuals of a chunk of samples at once: one residual block per chunk keeps Ceres' per-block
// overhead off the hot path. Without a loss the objective is the plain sum of squares; with one
// (cross-validation refits only) the residuals are √ρ-transformed, which leaves the objective
// Σρ(r²) — and so the estimate — unchanged.
template <int N>
struct ChunkResidual {
  ModelKind kind;
  const FitData* d;
  const int* idx;
  int count;
  double g_ref;
  LossKind loss;
  double scale;
  template <typename T>
  bool operator()(const T* theta, T* r) const {
    T p[N];
    internal_to_natural(kind, theta, g_ref, p);
    for (int j = 0; j < count; ++j) {
      const int i = idx[j];
      r[j] = sqrt_rho_residual(loss, scale,
                               model_force(kind, p, d->g_us[i], d->branch[i]) - T(d->force_n[i]));
    }
    return true;
  }
};

template <int N>
ceres::CostFunction* chunk_cost(ModelKind k, const FitData& d, const int* idx, int count,
                                double g_ref, LossKind loss, double scale) {
  return new ceres::AutoDiffCostFunction<ChunkResidual<N>, ceres::DYNAMIC, N>(
      new ChunkResidual<N>{k, &d, idx, count, g_ref, loss, scale}, count);
}

ceres::CostFunction* make_chunk_cost(ModelKind k, const FitData& d, const int* idx, int count,
                                     double g_ref, LossKind loss, double scale) {
  switch (parameter_count(k)) {
    case 2:
      return chunk_cost<2>(k, d, idx, count, g_ref, loss, scale);
    case 3:
      return chunk_cost<3>(k, d, idx, count, g_ref, loss, scale);
    case 4:
      return chunk_cost<4>(k, d, idx, count, g_ref, loss, scale);
    default:
      return chunk_cost<5>(k, d, idx, count, g_ref, loss, scale);
  }
}

constexpr int kChunk = 256;

std::unique_ptr<ceres::LossFunction> make_loss(LossKind k, double scale) {
  switch (k) {
    case LossKind::kNone:
      return nullptr;
    case LossKind::kHuber:
      return std::make_unique<ceres::HuberLoss>(scale);
    case LossKind::kCauchy:
      return std::make_unique<ceres::CauchyLoss>(scale);
  }
  return nullptr;
}

// ρ(r²) as Ceres defines it (ρ(s) = s for "none").
double rho(const ceres::LossFunction* loss, double r) {
  if (!loss) return r * r;
  double out[3];
  loss->Evaluate(r * r, out);
  return out[0];
}

std::vector<double> natural(ModelKind k, const std::vector<double>& th, double g_ref) {
  std::vector<double> p(th.size());
  internal_to_natural<double>(k, th.data(), g_ref, p.data());
  return p;
}

double predict(ModelKind k, const std::vector<double>& p, const FitData& d, int i) {
  return model_force<double>(k, p.data(), d.g_us[i], d.branch[i]);
}

// Closed-form least squares of F on columns `cols(i)` over idx, by the normal equations
// accumulated row by row: an N × ncol design matrix and its QR were the largest transient of a
// long log's fit (88 bytes a sample for five columns; issue 19, limits). The columns are O(1)
// (u = G/g_ref), and the result is only Ceres' starting point or a robust scale's centre.
template <typename Row>
Eigen::VectorXd lsq(const FitData& d, const std::vector<int>& idx, int ncol, Row row) {
  Eigen::MatrixXd ata = Eigen::MatrixXd::Zero(ncol, ncol);
  Eigen::VectorXd atb = Eigen::VectorXd::Zero(ncol);
  Eigen::MatrixXd a(1, ncol);
  for (int i : idx) {
    row(i, a.row(0));
    ata.noalias() += a.transpose() * a;
    atb.noalias() += a.transpose() * d.force_n[i];
  }
  return ata.colPivHouseholderQr().solve(atb);
}

std::vector<double> initial_guess(ModelKind k, const FitData& d, const std::vector<int>& idx,
                                  double g_ref) {
  double fmax = 0;
  for (int i : idx) fmax = std::max(fmax, d.force_n[i]);
  const double tiny = std::max(1e-6, 1e-3 * fmax);
  auto u = [&](int i) { return d.g_us[i] / g_ref; };
  switch (k) {
    case ModelKind::kLinear: {
      Eigen::VectorXd s = lsq(d, idx, 2, [&](int i, auto r) { r << u(i), 1.0; });
      return {std::log(std::max(s(0), tiny)), s(1)};
    }
    case ModelKind::kPower: {
      std::vector<int> pos;
      for (int i : idx)
        if (u(i) > 0 && d.force_n[i] > 0.05 * fmax) pos.push_back(i);
      if (pos.size() < 2) return {std::log(std::max(fmax, tiny)), 0.0};
      Eigen::MatrixXd A(pos.size(), 2);
      Eigen::VectorXd b(pos.size());
      for (size_t r = 0; r < pos.size(); ++r) {
        A(r, 0) = 1.0;
        A(r, 1) = std::log(u(pos[r]));
        b(r) = std::log(d.force_n[pos[r]]);
      }
      Eigen::VectorXd s = A.colPivHouseholderQr().solve(b);
      return {s(0), std::log(std::clamp(s(1), 0.05, 20.0))};
    }
    case ModelKind::kPoly2: {
      Eigen::VectorXd s = lsq(d, idx, 3, [&](int i, auto r) { r << 1.0, u(i), u(i) * u(i); });
      return {s(0), s(1), s(2)};
    }
    case ModelKind::kPoly3: {
      Eigen::VectorXd s =
          lsq(d, idx, 4, [&](int i, auto r) { r << 1.0, u(i), u(i) * u(i), u(i) * u(i) * u(i); });
      return {s(0), s(1), s(2), s(3)};
    }
    case ModelKind::kHysteresis: {
      Eigen::VectorXd s = lsq(d, idx, 5, [&](int i, auto r) {
        const double L = d.branch[i] > 0 ? 1.0 : 0.0, U = 1.0 - L;
        r << 1.0, L * u(i), L * u(i) * u(i), U * u(i), U * u(i) * u(i);
      });
      return {s(0), std::log(std::max(s(1), tiny)), s(2), std::log(std::max(s(3), tiny)), s(4)};
    }
  }
  return {};
}

// (JᵀJ)⁻¹ at θ, J the Jacobian of the raw residuals r = F_model − F over idx with each row
// corrected for the robust loss as Ceres' Covariance does (ceres/internal/corrector.cc), and
// DENSE_SVD's rank test: false when σ_min/σ_max < √1e-14 (λ = σ² for the eigenvalues of JᵀJ).
// Accumulated chunk by chunk (p × p) instead of through ceres::Covariance, which holds the N × p
// Jacobian four times over (CRS, dense, QR, thin U): ≈ 36 bytes a sample per parameter, the
// largest part of a 10⁷-sample fit's 3.3 GB peak (issue 19, limits). tests/calibrate/test_fit.cpp
// checks it against ceres::Covariance.
bool theta_covariance(ModelKind kind, const FitData& d, const std::vector<int>& idx, double g_ref,
                      const ceres::LossFunction* loss, const std::vector<double>& theta,
                      Eigen::MatrixXd* cov) {
  const int p = parameter_count(kind);
  const int n = static_cast<int>(idx.size());
  Eigen::MatrixXd jtj = Eigen::MatrixXd::Zero(p, p);
  std::vector<double> r(kChunk), jac(static_cast<size_t>(kChunk * p));
  for (int a = 0; a < n; a += kChunk) {
    const int count = std::min(kChunk, n - a);
    const std::unique_ptr<ceres::CostFunction> cost(
        make_chunk_cost(kind, d, idx.data() + a, count, g_ref, LossKind::kNone, 0));
    const double* params[] = {theta.data()};
    double* jacobians[] = {jac.data()};
    if (!cost->Evaluate(params, r.data(), jacobians)) return false;
    for (int i = 0; i < count; ++i) {
      Eigen::Map<Eigen::RowVectorXd> row(jac.data() + static_cast<size_t>(i * p), p);
      if (loss) {
        // One residual's corrector: J ← √ρ′·(1 − α)·J, 1 − α = √(1 + 2sρ″/ρ′) when ρ″ > 0 and
        // s > 0, else 1 (Huber's and Cauchy's ρ″ ≤ 0: the row is scaled by √ρ′).
        const double sq = r[static_cast<size_t>(i)] * r[static_cast<size_t>(i)];
        double rho3[3];
        loss->Evaluate(sq, rho3);
        double scale = std::sqrt(rho3[1]);
        if (sq > 0 && rho3[2] > 0) scale *= std::sqrt(1 + 2 * sq * rho3[2] / rho3[1]);
        row *= scale;
      }
      jtj.noalias() += row.transpose() * row;
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(jtj);
  const Eigen::VectorXd& lam = es.eigenvalues();  // ascending
  if (es.info() != Eigen::Success || !(lam(p - 1) > 0) || !(lam(0) >= 1e-14 * lam(p - 1)))
    return false;
  *cov = es.eigenvectors() * lam.cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
  return true;
}

}  // namespace

double default_loss_scale(const FitData& d, LossKind loss) {
  if (loss == LossKind::kNone || d.size() < 3) return 0;
  std::vector<int> all(d.size());
  std::iota(all.begin(), all.end(), 0);
  Eigen::VectorXd s = lsq(d, all, 2, [&](int i, auto r) { r << d.g_us[i], 1.0; });
  std::vector<double> res(d.size());
  for (size_t i = 0; i < d.size(); ++i) res[i] = s(0) * d.g_us[i] + s(1) - d.force_n[i];
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  const double med = median(res);
  for (double& r : res) r = std::abs(r - med);
  const double sigma = std::max(1.4826 * median(res), 1e-6);
  return (loss == LossKind::kHuber ? 1.345 : 2.385) * sigma;
}

ModelFit fit_model(ModelKind kind, const FitData& d, const std::vector<int>& idx_in, double g_ref,
                   LossKind loss_kind, double loss_scale, const std::vector<double>* theta0,
                   bool with_covariance) {
  std::vector<int> idx = idx_in;
  if (idx.empty()) {
    idx.resize(d.size());
    std::iota(idx.begin(), idx.end(), 0);
  }
  ModelFit m;
  m.kind = kind;
  const int p = parameter_count(kind);
  const int n = static_cast<int>(idx.size());
  if (n <= p + 1) {
    m.failure =
        "too few samples (" + std::to_string(n) + ") for " + std::to_string(p) + " parameters";
    return m;
  }
  if (kind == ModelKind::kHysteresis) {
    int nl = 0;
    for (int i : idx) nl += d.branch[i] > 0;
    if (nl < 3 || n - nl < 3) {
      m.failure = "needs loading and unloading samples";
      return m;
    }
  }
  m.theta = theta0 ? *theta0 : initial_guess(kind, d, idx, g_ref);
  const std::unique_ptr<ceres::LossFunction> loss = make_loss(loss_kind, loss_scale);

  ceres::Problem::Options po;
  po.enable_fast_removal = false;
  // Every block has the one parameter block of known size: Ceres' per-block checks only cost time.
  po.disable_all_safety_checks = true;
  ceres::Problem problem(po);
  // Σρ(r²) through √ρ-transformed residuals in chunks of samples, with or without a loss: the
  // same estimate as ceres::HuberLoss / CauchyLoss on one block a sample (tests/calibrate), in a
  // fraction of the memory (a residual block per sample cost ≈ 200 bytes; issue 19, limits).
  for (int a = 0; a < n; a += kChunk)
    problem.AddResidualBlock(make_chunk_cost(kind, d, idx.data() + a, std::min(kChunk, n - a),
                                             g_ref, loss ? loss_kind : LossKind::kNone, loss_scale),
                             nullptr, m.theta.data());
  ceres::Solver::Options so;
  // p ≤ 5 columns: the normal equations are tiny and well conditioned in θ (u = G/g_ref is O(1)).
  so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.max_num_iterations = 100;
  // Full fits converge tightly (their parameters are reported); cross-validation refits start from
  // the full fit and only need predictions, so Ceres' default tolerances suffice.
  so.function_tolerance = with_covariance ? 1e-12 : 1e-6;
  so.gradient_tolerance = with_covariance ? 1e-12 : 1e-10;
  so.parameter_tolerance = with_covariance ? 1e-12 : 1e-8;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (!summary.IsSolutionUsable()) {
    m.failure = "Ceres: " + summary.message;
    return m;
  }
  m.iterations = static_cast<int>(summary.iterations.size());
  m.params = natural(kind, m.theta, g_ref);
  for (double v : m.params)
    if (!std::isfinite(v)) {
      m.failure = "non-finite parameters";
      return m;
    }

  // Fit figures on the fitted samples.
  double sse = 0, sae = 0, mx = 0, mean = 0, sum_rho = 0;
  for (int i : idx) mean += d.force_n[i];
  mean /= n;
  double sst = 0;
  for (int i : idx) {
    const double r = predict(kind, m.params, d, i) - d.force_n[i];
    sse += r * r;
    sae += std::abs(r);
    mx = std::max(mx, std::abs(r));
    sst += (d.force_n[i] - mean) * (d.force_n[i] - mean);
    sum_rho += rho(loss.get(), r);
  }
  m.rmse = std::sqrt(sse / n);
  m.mae = sae / n;
  m.max_error = mx;
  m.r_squared = sst > 0 ? 1.0 - sse / sst : 0.0;
  // Gaussian log-likelihood with the variance estimated: k = p + 1 free parameters.
  const double ll_term = n * std::log(std::max(sse / n, 1e-300));
  m.aic = ll_term + 2.0 * (p + 1);
  m.bic = ll_term + std::log(static_cast<double>(n)) * (p + 1);
  m.residual_variance = sum_rho / (n - p);

  if (with_covariance) {
    Eigen::MatrixXd ct;
    if (!theta_covariance(kind, d, idx, g_ref, loss.get(), m.theta, &ct)) {
      m.failure = "covariance not computable (parameters not determined by the data)";
      return m;
    }
    // Jacobian of θ → p by forward-mode autodiff.
    using J = ceres::Jet<double, kMaxParameters>;
    J th[kMaxParameters], pn[kMaxParameters];
    for (int i = 0; i < p; ++i) th[i] = J(m.theta[i], i);
    internal_to_natural<J>(kind, th, g_ref, pn);
    Eigen::MatrixXd jac(p, p);
    for (int r = 0; r < p; ++r) jac.row(r) = pn[r].v.head(p).transpose();
    m.covariance = jac * ct * jac.transpose() * m.residual_variance;
    for (int i = 0; i < p * p; ++i)
      if (!std::isfinite(m.covariance.data()[i])) {
        m.failure = "non-finite covariance";
        return m;
      }
  }
  m.ok = true;
  return m;
}

namespace {

// Fold of every sample; returns the method used.
std::string assign_folds(const FitData& d, int k, const std::string& method, std::uint64_t seed,
                         std::vector<int>& fold) {
  std::set<int> cycles(d.cycle.begin(), d.cycle.end());
  const bool by_cycle =
      method == "cycle" || (method == "auto" && static_cast<int>(cycles.size()) >= k);
  fold.assign(d.size(), 0);
  if (by_cycle) {
    std::vector<int> order(cycles.begin(), cycles.end());
    for (size_t i = 0; i < d.size(); ++i) {
      const int rank = static_cast<int>(std::lower_bound(order.begin(), order.end(), d.cycle[i]) -
                                        order.begin());
      fold[i] = rank % k;
    }
    return "cycle";
  }
  std::vector<int> perm(d.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::mt19937_64 rng(seed);
  // Fisher–Yates with our own draws: std::shuffle's algorithm is implementation-defined, and the
  // folds must be the same on every platform for the same seed.
  for (size_t i = perm.size(); i > 1; --i) {
    const size_t j = static_cast<size_t>(rng() % i);
    std::swap(perm[i - 1], perm[j]);
  }
  for (size_t r = 0; r < perm.size(); ++r) fold[perm[r]] = static_cast<int>(r % k);
  return "shuffle";
}

void cross_validate(ModelFit& m, const FitData& d, const std::vector<int>& fold, int k,
                    double g_ref, LossKind loss_kind, double scale) {
  const std::unique_ptr<ceres::LossFunction> loss = make_loss(loss_kind, scale);
  double sse = 0, srho = 0;
  int n = 0;
  std::vector<double> fold_score;
  for (int f = 0; f < k; ++f) {
    std::vector<int> train, test;
    for (size_t i = 0; i < d.size(); ++i)
      (fold[i] == f ? test : train).push_back(static_cast<int>(i));
    if (test.empty()) continue;
    ModelFit t = fit_model(m.kind, d, train, g_ref, loss_kind, scale, &m.theta, false);
    if (!t.ok) {
      m.ok = false;
      m.failure = "cross-validation fold " + std::to_string(f) + ": " + t.failure;
      return;
    }
    double fr = 0;
    for (int i : test) {
      const double r = predict(m.kind, t.params, d, i) - d.force_n[i];
      sse += r * r;
      const double q = rho(loss.get(), r);
      srho += q;
      fr += q;
      ++n;
    }
    fold_score.push_back(std::sqrt(fr / test.size()));
  }
  m.cv_rmse = std::sqrt(sse / std::max(n, 1));
  m.cv_score = std::sqrt(srho / std::max(n, 1));
  if (fold_score.size() > 1) {
    double mean = 0, var = 0;
    for (double s : fold_score) mean += s;
    mean /= fold_score.size();
    for (double s : fold_score) var += (s - mean) * (s - mean);
    var /= (fold_score.size() - 1);
    m.cv_score_se = std::sqrt(var / fold_score.size());
  }
}

}  // namespace

SensorFit fit_sensor(const SensorSeries& s, const model::SensorFrontEnd& fe,
                     const FitOptions& opt) {
  SensorFit out;
  SensorCalibration& cal = out.calibration;
  cal.sensor = s.sensor;
  cal.adc_bits = fe.adc_bits;
  cal.v_ref_v = fe.v_ref_v;
  cal.feedback_resistance_ohm = fe.feedback_resistance_ohm;
  cal.adc_reference_v = fe.adc_reference_v;
  cal.adc_saturation = s.saturation_code;

  FitData& d = out.data;
  int saturated = 0;
  double amin = 1e300, amax = -1e300;
  for (size_t i = 0; i < s.size(); ++i) {
    saturated += s.saturated[i] != 0;
    if (!s.used[i]) continue;
    d.g_us.push_back(cal.conductance_us(s.adc[i]));
    d.force_n.push_back(s.force_n[i]);
    d.branch.push_back(s.branch[i]);
    d.cycle.push_back(s.cycle[i]);
    amin = std::min(amin, s.adc[i]);
    amax = std::max(amax, s.adc[i]);
    cal.full_scale_n = std::max(cal.full_scale_n, s.force_n[i]);
  }
  const std::string src = s.sources.empty() ? std::string() : s.sources.front();
  if (d.size() < 20)
    throw InputError(src, 0, s.sensor,
                     "only " + std::to_string(d.size()) +
                         " usable samples (not saturated, not in a skipped cycle); need ≥ 20");
  if (!(cal.full_scale_n > 0) || amax <= amin)
    throw InputError(src, 0, s.sensor, "the record spans no force or no ADC range");
  cal.adc_min = static_cast<int>(std::floor(amin));
  cal.adc_max = static_cast<int>(std::ceil(amax));
  cal.metrics.samples_used = static_cast<int>(d.size());
  cal.metrics.samples_saturated = saturated;

  const double g_ref = cal.conductance_us(std::ldexp(1.0, fe.adc_bits) - 1.0);
  const double scale =
      opt.loss == LossKind::kNone
          ? 0.0
          : (opt.loss_scale_n > 0 ? opt.loss_scale_n : default_loss_scale(d, opt.loss));
  cal.loss = loss_name(opt.loss);
  cal.loss_scale_n = scale;

  std::vector<ModelKind> kinds;
  if (opt.model == "auto") {
    if (opt.candidates.empty()) {
      kinds = all_models();
    } else {
      for (const auto& c : opt.candidates) kinds.push_back(model_from_name(c));
    }
  } else {
    kinds.push_back(model_from_name(opt.model));
  }
  const int k = std::max(2, opt.cv_folds);
  std::vector<int> fold;
  out.fold_method = assign_folds(d, k, opt.fold_method, opt.seed, fold);
  out.folds = k;

  for (ModelKind kind : kinds) {
    ModelFit m = fit_model(kind, d, {}, g_ref, opt.loss, scale, nullptr, true);
    if (m.ok) cross_validate(m, d, fold, k, g_ref, opt.loss, scale);
    if (opt.progress)
      opt.progress(s.sensor + ": model " + std::to_string(out.candidates.size() + 1) + "/" +
                   std::to_string(kinds.size()) + " " + model_name(kind) +
                   (m.ok ? ", CV RMSE " + io::fmt("%.4g", m.cv_rmse) + " N" : ": " + m.failure));
    out.candidates.push_back(std::move(m));
  }
  const ModelFit* best = nullptr;
  for (const auto& m : out.candidates)
    if (m.ok && (!best || m.cv_score < best->cv_score)) best = &m;
  if (!best) {
    std::string why;
    for (const auto& m : out.candidates) why += " " + model_name(m.kind) + ": " + m.failure + ";";
    throw InputError(src, 0, s.sensor, "no model could be fitted:" + why);
  }
  const ModelFit* chosen = best;
  if (kinds.size() > 1) {
    const double limit = best->cv_score + best->cv_score_se;
    for (const auto& m : out.candidates) {
      if (!m.ok || m.cv_score > limit) continue;
      if (parameter_count(m.kind) < parameter_count(chosen->kind)) chosen = &m;
    }
  }
  cal.model = model_name(chosen->kind);
  cal.parameter_names = parameter_names(chosen->kind);
  cal.parameters = chosen->params;
  cal.covariance = chosen->covariance;
  cal.standard_errors.clear();
  for (int i = 0; i < cal.covariance.rows(); ++i)
    cal.standard_errors.push_back(std::sqrt(std::max(0.0, cal.covariance(i, i))));
  FitMetrics& mt = cal.metrics;
  mt.rmse_n = chosen->rmse;
  mt.mae_n = chosen->mae;
  mt.max_error_n = chosen->max_error;
  mt.rmse_percent_fs = 100.0 * chosen->rmse / cal.full_scale_n;
  mt.max_error_percent_fs = 100.0 * chosen->max_error / cal.full_scale_n;
  mt.r_squared = chosen->r_squared;
  mt.cv_rmse_n = chosen->cv_rmse;
  mt.aic = chosen->aic;
  mt.bic = chosen->bic;
  mt.hysteresis_percent_fs = hysteresis_percent_fs(s, cal.full_scale_n);
  mt.repeatability_percent_fs = repeatability_percent_fs(s, cal.full_scale_n);
  return out;
}

}  // namespace foldhand::calibrate
