#pragma once
// Ceres fits of the calibration models (calibrate/models.hpp) to one sensor's record, with robust
// losses, parameter covariance, k-fold cross-validation and model selection.
//
//  - One residual block per sample, r = F_model(G) − F_tester, autodiff on the internal
//    parameters θ (positivity by exp, conductance normalised); one shared loss function: none,
//    Huber or Cauchy with scale `loss_scale_n` (N). The default scale is 1.345·σ (Huber) or
//    2.385·σ (Cauchy) — the 95 %-efficiency constants — with σ = 1.4826·MAD of the residuals of a
//    closed-form linear least-squares fit.
//  - Covariance: ceres::Covariance (DENSE_SVD) of θ, scaled by the residual variance
//    s² = Σρ(r²)/(n − p), mapped to the natural parameters by the Jacobian of θ → p (autodiff).
//  - Cross-validation: k folds by cycle (fold = cycle index mod k) when the record has ≥ k cycles,
//    else by a seeded shuffle; the criterion is the held-out root mean loss (the RMSE for "none").
//  - `auto` picks, among the candidates, the one with the fewest parameters whose CV criterion is
//    within one standard error of the best (the one-standard-error rule).
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "calibrate/calibration.hpp"
#include "calibrate/models.hpp"
#include "calibrate/series.hpp"
#include "model/hand/hand.hpp"

namespace foldhand::calibrate {

enum class LossKind { kNone, kHuber, kCauchy };
std::string loss_name(LossKind k);
LossKind loss_from_name(const std::string& s);  // throws std::invalid_argument

struct FitOptions {
  std::string model = "auto";           // a model name or "auto"
  std::vector<std::string> candidates;  // for auto; empty = all models
  LossKind loss = LossKind::kNone;
  double loss_scale_n = 0;  // 0 = default (see above)
  int cv_folds = 5;
  std::string fold_method = "auto";  // auto | cycle | shuffle
  std::uint64_t seed = 1;
  // Called with one line as each candidate model is fitted and cross-validated: a 10⁷-sample log
  // takes about ten seconds a model, so long fits show they are moving (issue 19, limits).
  std::function<void(const std::string&)> progress;
};

// The samples a fit sees: conductance (µS), force (N), branch, cycle.
struct FitData {
  std::vector<double> g_us, force_n;
  std::vector<int> branch, cycle;
  size_t size() const { return g_us.size(); }
};

struct ModelFit {
  ModelKind kind = ModelKind::kLinear;
  bool ok = false;
  std::string failure;         // why a candidate could not be used
  std::vector<double> theta;   // internal
  std::vector<double> params;  // natural
  Eigen::MatrixXd covariance;  // natural, scaled by residual variance
  double residual_variance = 0;
  int iterations = 0;
  double rmse = 0, mae = 0, max_error = 0, r_squared = 0, aic = 0, bic = 0;
  double cv_rmse = 0, cv_score = 0, cv_score_se = 0;
};

// Fits one model on data[idx] (all samples when idx is empty). `theta0`: warm start, or nullptr
// for the closed-form initial guess. Throws std::runtime_error if Ceres fails outright.
ModelFit fit_model(ModelKind kind, const FitData& data, const std::vector<int>& idx,
                   double g_ref_us, LossKind loss, double loss_scale_n,
                   const std::vector<double>* theta0, bool with_covariance);

// Default robust scale (N) for `loss` from the data (see above); 0 for kNone.
double default_loss_scale(const FitData& data, LossKind loss);

struct SensorFit {
  SensorCalibration calibration;
  std::vector<ModelFit> candidates;  // every model tried, in all_models() order
  std::string fold_method;           // "cycle" or "shuffle"
  int folds = 0;
  FitData data;  // the samples fitted
};

// Fits `series` (already preprocessed) for the sensor's front end. Throws InputError when the
// record has too few usable samples.
SensorFit fit_sensor(const SensorSeries& series, const model::SensorFrontEnd& front_end,
                     const FitOptions& options);

}  // namespace foldhand::calibrate
