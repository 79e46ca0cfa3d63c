// Fits against the generator's known curve (calibrate/generator.hpp): recovery within stated
// tolerances, robust vs plain least squares with 5 % spikes, model selection, covariance against
// the spread of fits over independent seeds and against ceres::Covariance, preprocessing,
// alignment, determinism.
#include <gtest/gtest.h>

#include <ceres/ceres.h>

#include <cmath>
#include <numeric>

#include "calibrate/alignment.hpp"
#include "calibrate/calibration.hpp"
#include "calibrate/fit.hpp"
#include "calibrate/generator.hpp"
#include "calibrate/preprocess.hpp"
#include "model/hand/default_hand.hpp"

using namespace foldhand;
using namespace foldhand::calibrate;

namespace {

model::SensorFrontEnd front_end() {
  return model::default_hand().sensors.front().front_end;
}

SensorSeries series_from(const GeneratedRecord& r, int skip_cycles) {
  SensorSeries s;
  s.sensor = "test_tip";
  s.time_s = r.time_s;
  s.force_n = r.force_n;
  s.adc = r.adc;
  PreprocessOptions p;
  p.skip_cycles = skip_cycles;
  preprocess(s, 12, p);
  return s;
}

// Largest |force_n − truth| over the calibration's valid ADC range (201 points).
double max_curve_error(const SensorCalibration& c, const GeneratorOptions& g) {
  double worst = 0;
  for (int j = 0; j <= 200; ++j) {
    const double a = c.adc_min + (c.adc_max - c.adc_min) * j / 200.0;
    worst = std::max(worst, std::abs(c.force_n(a) - generator_truth_force_n(g, a)));
  }
  return worst;
}

GeneratorOptions clean_linear(std::uint64_t seed) {
  GeneratorOptions g;
  g.seed = seed;
  g.nonlinearity = 0;
  g.hysteresis = 0;
  g.creep_per_decade = 0;
  g.conditioning_cycles = 0;
  return g;
}

}  // namespace

// Linear generator (no non-linearity, hysteresis or creep): F = (G − G_os)/s exactly, so the linear
// model's parameters are known analytically: a = 1/s, c = −G_os/s with G_os = V_os/(|V_ref|·R_F).
TEST(Fit, LinearRecoversAnalyticParameters) {
  const GeneratorOptions g = clean_linear(11);
  const SensorSeries s = series_from(generate_record(g), 0);
  FitOptions opt;
  opt.model = "linear";
  const SensorFit f = fit_sensor(s, front_end(), opt);
  const SensorCalibration& c = f.calibration;
  const double a_true = 1.0 / g.sensitivity_us_per_n;
  const double g_os = g.amplifier_offset_v / (1.0 * 10e3) * 1e6;
  const double c_true = -g_os / g.sensitivity_us_per_n;
  ASSERT_EQ(c.model, "linear");
  // Within 4 standard errors (the reported uncertainty is the yardstick) ...
  EXPECT_NEAR(c.parameters[0], a_true, 4 * c.standard_errors[0]);
  EXPECT_NEAR(c.parameters[1], c_true, 4 * c.standard_errors[1]);
  // ... and the curve within 0.1 N (0.22 % of the 44.5 N range) everywhere in range.
  EXPECT_LT(max_curve_error(c, g), 0.1);
  EXPECT_GT(c.metrics.r_squared, 0.999);
}

// The default generator: non-linearity 4 %, hysteresis h = 6 %, log-time creep, 12-bit noise,
// saturating conditioning cycles. `auto` (conditioning cycles skipped) must recover the static
// curve within 2 % FS (0.89 N) over the valid range; linear alone cannot do better than the
// non-linearity allows, the chosen model must beat it.
TEST(Fit, AutoRecoversMessyCurveWithinTwoPercentFs) {
  GeneratorOptions g;
  g.seed = 5;
  const SensorSeries s = series_from(generate_record(g), g.conditioning_cycles);
  EXPECT_EQ(s.cycles, g.conditioning_cycles + g.cycles);
  FitOptions opt;
  const SensorFit f = fit_sensor(s, front_end(), opt);
  const double err = max_curve_error(f.calibration, g);
  std::printf("auto chose %s, max curve error %.3f N\n", f.calibration.model.c_str(), err);
  EXPECT_LT(err, 0.02 * g.full_scale_n);
  EXPECT_GT(f.calibration.metrics.samples_saturated, 0);
  EXPECT_LT(f.calibration.adc_max, f.calibration.adc_saturation);
  // Data-driven hysteresis ≈ h/2 = 3 % FS (creep adds to it); the datasheet bound is 4.5 %.
  EXPECT_GT(f.calibration.metrics.hysteresis_percent_fs, 1.5);
  EXPECT_LT(f.calibration.metrics.hysteresis_percent_fs, 6.0);
}

// 5 % spikes of 300–900 counts: Huber (default scale 1.345·σ_MAD) stays close to the truth, plain
// least squares does not; checked on the curve error, over 3 seeds.
TEST(Fit, HuberBeatsLeastSquaresWithSpikes) {
  for (std::uint64_t seed : {21u, 22u, 23u}) {
    GeneratorOptions g = clean_linear(seed);
    g.spike_fraction = 0.05;
    const SensorSeries s = series_from(generate_record(g), 0);
    FitOptions ls, hub;
    ls.model = hub.model = "linear";
    hub.loss = LossKind::kHuber;
    const double e_ls = max_curve_error(fit_sensor(s, front_end(), ls).calibration, g);
    const SensorFit fh = fit_sensor(s, front_end(), hub);
    const double e_h = max_curve_error(fh.calibration, g);
    std::printf("seed %d: LS %.3f N, Huber %.3f N (scale %.3f N)\n", static_cast<int>(seed), e_ls,
                e_h, fh.calibration.loss_scale_n);
    EXPECT_LT(e_h, 0.5 * e_ls);
    EXPECT_LT(e_h, 0.3);
    EXPECT_EQ(fh.calibration.loss, "huber");
    EXPECT_GT(fh.calibration.loss_scale_n, 0);
  }
}

TEST(Fit, CauchyAlsoRejectsSpikes) {
  GeneratorOptions g = clean_linear(31);
  g.spike_fraction = 0.05;
  const SensorSeries s = series_from(generate_record(g), 0);
  FitOptions ls, ca;
  ls.model = ca.model = "linear";
  ca.loss = LossKind::kCauchy;
  ca.loss_scale_n = 0.5;  // stated explicitly
  const SensorFit fc = fit_sensor(s, front_end(), ca);
  EXPECT_DOUBLE_EQ(fc.calibration.loss_scale_n, 0.5);
  EXPECT_LT(max_curve_error(fc.calibration, g),
            0.5 * max_curve_error(fit_sensor(s, front_end(), ls).calibration, g));
}

// Selection: a linear sensor → linear; a strongly curved one → not linear; strong hysteresis →
// the hysteresis model.
TEST(Fit, AutoPicksSensibly) {
  {
    const SensorSeries s = series_from(generate_record(clean_linear(41)), 0);
    EXPECT_EQ(fit_sensor(s, front_end(), {}).calibration.model, "linear");
  }
  {
    GeneratorOptions g = clean_linear(42);
    g.nonlinearity = 0.4;
    const SensorFit f = fit_sensor(series_from(generate_record(g), 0), front_end(), {});
    EXPECT_NE(f.calibration.model, "linear");
    EXPECT_NE(f.calibration.model, "hysteresis");
    EXPECT_LT(max_curve_error(f.calibration, g), 0.01 * g.full_scale_n) << f.calibration.model;
  }
  {
    GeneratorOptions g = clean_linear(43);
    g.hysteresis = 0.2;
    const SensorFit f = fit_sensor(series_from(generate_record(g), 0), front_end(), {});
    EXPECT_EQ(f.calibration.model, "hysteresis");
  }
}

// Second method for the uncertainty: the standard deviation of the fitted parameters over 40
// independent records must match the standard errors the covariance reports (ratio 0.7…1.4; the
// sampling error of a standard deviation from 40 draws is about 11 %).
TEST(Fit, CovarianceMatchesSpreadOverSeeds) {
  const int n = 40;
  std::vector<double> a, c, se_a, se_c, band;
  for (int k = 0; k < n; ++k) {
    GeneratorOptions g = clean_linear(1000 + k);
    g.sample_rate_hz = 10;
    g.cycles = 4;
    FitOptions opt;
    opt.model = "linear";
    const SensorCalibration cal =
        fit_sensor(series_from(generate_record(g), 0), front_end(), opt).calibration;
    a.push_back(cal.parameters[0]);
    c.push_back(cal.parameters[1]);
    se_a.push_back(cal.standard_errors[0]);
    se_c.push_back(cal.standard_errors[1]);
  }
  auto sd = [](const std::vector<double>& v) {
    const double m = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / (v.size() - 1));
  };
  auto mean = [](const std::vector<double>& v) {
    return std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  };
  const double ra = sd(a) / mean(se_a), rc = sd(c) / mean(se_c);
  std::printf("spread/SE: a %.3f, c %.3f\n", ra, rc);
  EXPECT_GT(ra, 0.7);
  EXPECT_LT(ra, 1.4);
  EXPECT_GT(rc, 0.7);
  EXPECT_LT(rc, 1.4);
}

// The band is the delta method: check force_band_n against a finite-difference gradient.
TEST(Fit, BandIsDeltaMethod) {
  GeneratorOptions g;
  g.seed = 7;
  FitOptions opt;
  opt.model = "poly3";
  const SensorCalibration cal =
      fit_sensor(series_from(generate_record(g), 3), front_end(), opt).calibration;
  const double adc = 2000;
  const int p = static_cast<int>(cal.parameters.size());
  Eigen::VectorXd grad(p);
  for (int i = 0; i < p; ++i) {
    SensorCalibration hi = cal, lo = cal;
    const double h = 1e-6 * std::max(1e-12, std::abs(cal.parameters[i]));
    hi.parameters[i] += h;
    lo.parameters[i] -= h;
    grad(i) = (hi.force_n(adc) - lo.force_n(adc)) / (2 * h);
  }
  const double sd = std::sqrt(grad.dot(cal.covariance * grad));
  // Thousands of residual degrees of freedom: the t quantile is 1.96 to three digits.
  EXPECT_NEAR(cal.force_band_n(adc), 1.96 * sd, 2e-3 * 1.96 * sd);
}

TEST(Fit, CrossValidationFoldsRecordedAndSeeded) {
  GeneratorOptions g;
  g.seed = 9;
  const SensorSeries s = series_from(generate_record(g), 3);
  FitOptions by_cycle;
  by_cycle.model = "poly2";
  EXPECT_EQ(fit_sensor(s, front_end(), by_cycle).fold_method, "cycle");
  FitOptions shuf = by_cycle;
  shuf.fold_method = "shuffle";
  shuf.seed = 1;
  const SensorFit a = fit_sensor(s, front_end(), shuf), b = fit_sensor(s, front_end(), shuf);
  EXPECT_EQ(a.fold_method, "shuffle");
  EXPECT_EQ(a.calibration.metrics.cv_rmse_n, b.calibration.metrics.cv_rmse_n);
  shuf.seed = 2;
  EXPECT_NE(fit_sensor(s, front_end(), shuf).calibration.metrics.cv_rmse_n,
            a.calibration.metrics.cv_rmse_n);
  FitOptions k3 = by_cycle;
  k3.cv_folds = 3;
  EXPECT_EQ(fit_sensor(s, front_end(), k3).folds, 3);
}

TEST(Fit, DeterministicJson) {
  GeneratorOptions g;
  g.seed = 3;
  const SensorSeries s = series_from(generate_record(g), 3);
  auto once = [&] {
    CalibrationSet set;
    set.tool_version = "test";
    set.sensors.push_back(fit_sensor(s, front_end(), {}).calibration);
    return calibration_to_json(set);
  };
  EXPECT_EQ(once(), once());
}

TEST(Preprocess, CyclesBranchesSaturation) {
  GeneratorOptions g;
  g.seed = 4;
  const GeneratedRecord r = generate_record(g);
  const SensorSeries s = series_from(r, 3);
  EXPECT_EQ(s.cycles, 11);
  // The rail (3.2 V → code 3971) lies below full scale: it must be detected.
  EXPECT_LT(s.saturation_code, 4095);
  EXPECT_GT(s.saturation_code, 3900);
  size_t agree = 0, moving = 0, used_conditioning = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s.cycle[i] < 3 && s.used[i]) ++used_conditioning;
    // Compare branch labels where the force is clearly moving (not at rest or hold).
    if (i > 0 && std::abs(r.force_true_n[i] - r.force_true_n[i - 1]) > 1e-9) {
      ++moving;
      agree += s.branch[i] == r.branch[i];
    }
  }
  EXPECT_EQ(used_conditioning, 0u);
  EXPECT_GT(static_cast<double>(agree) / moving, 0.98);
}

// Two-stream alignment: a known clock offset, recovered within 3σ + half a sample of the truth, σ
// positive and below two samples.
TEST(Alignment, RecoversKnownOffset) {
  GeneratorOptions g;
  g.seed = 12;
  g.sample_rate_hz = 50;
  const GeneratedRecord r = generate_record(g);
  const double offset = 13.37;
  std::vector<double> tc, adc;
  for (size_t i = 0; i < r.time_s.size(); i += 2) {  // controller at 25 Hz
    tc.push_back(r.time_s[i] + offset);
    adc.push_back(r.adc[i]);
  }
  AlignmentOptions opt;
  const Alignment a = estimate_offset(r.time_s, r.force_n, tc, adc, opt);
  std::printf("offset %.4f ± %.4f s (truth %.4f)\n", a.offset_s, a.sigma_s, offset);
  EXPECT_NEAR(a.offset_s, offset, 3 * a.sigma_s + 0.5 * a.grid_dt_s);
  EXPECT_GT(a.sigma_s, 0);
  EXPECT_LT(a.sigma_s, 2 * a.grid_dt_s);
  EXPECT_GT(a.peak_correlation, 0.9);
}

TEST(Alignment, InterpolateOutsideIsNan) {
  const auto v = interpolate({0, 1, 2}, {0, 10, 20}, {-1, 0.5, 2, 3});
  EXPECT_TRUE(std::isnan(v[0]));
  EXPECT_DOUBLE_EQ(v[1], 5);
  EXPECT_DOUBLE_EQ(v[2], 20);
  EXPECT_TRUE(std::isnan(v[3]));
}

namespace {

// The oracle of the next test: one residual block a sample, in the natural parameters, with
// ceres::HuberLoss / CauchyLoss as such, solved by Ceres and its covariance by ceres::Covariance
// (DENSE_SVD) — the route the reported fit took before issue 19 bounded its memory.
template <int N>
struct NaturalResidual {
  ModelKind kind;
  double g_us, force_n;
  int branch;
  template <typename T>
  bool operator()(const T* p, T* r) const {
    r[0] = model_force(kind, p, g_us, branch) - T(force_n);
    return true;
  }
};

struct CeresOracle {
  std::vector<double> params;
  Eigen::MatrixXd covariance;  // of the parameters, not yet scaled by the residual variance
};

template <int N>
CeresOracle ceres_per_sample_fit(ModelKind kind, const FitData& d, LossKind loss_kind, double scale,
                                 std::vector<double> start) {
  ceres::Problem problem;
  for (size_t i = 0; i < d.size(); ++i) {
    ceres::LossFunction* loss = nullptr;
    if (loss_kind == LossKind::kHuber) loss = new ceres::HuberLoss(scale);
    if (loss_kind == LossKind::kCauchy) loss = new ceres::CauchyLoss(scale);
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<NaturalResidual<N>, 1, N>(
            new NaturalResidual<N>{kind, d.g_us[i], d.force_n[i], d.branch[i]}),
        loss, start.data());
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.function_tolerance = so.gradient_tolerance = so.parameter_tolerance = 1e-14;
  so.max_num_iterations = 200;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> blocks{{start.data(), start.data()}};
  CeresOracle out;
  if (!summary.IsSolutionUsable() || !cov.Compute(blocks, &problem)) return out;
  Eigen::Matrix<double, N, N, Eigen::RowMajor> c;
  cov.GetCovarianceBlock(start.data(), start.data(), c.data());
  out.params = start;
  out.covariance = c;
  return out;
}

}  // namespace

// The reported fit minimises Σρ(r²) through √ρ residuals in chunks and accumulates its covariance
// chunk by chunk (bounded memory, issue 19). Second method: Ceres with its loss per sample and
// ceres::Covariance, in the natural parameters (so the θ → p transform is checked too, the
// covariance being invariant under reparametrisation to first order, exactly at the optimum).
TEST(Fit, ChunkedFitAndCovarianceMatchCeresPerSample) {
  GeneratorOptions g = clean_linear(51);
  g.spike_fraction = 0.05;
  const SensorSeries s = series_from(generate_record(g), 0);
  const SensorFit base = fit_sensor(s, front_end(), {});
  const double g_ref = base.calibration.conductance_us(4095);
  for (LossKind k : {LossKind::kNone, LossKind::kHuber, LossKind::kCauchy}) {
    for (ModelKind m : {ModelKind::kLinear, ModelKind::kPoly2}) {
      const ModelFit a = fit_model(m, base.data, {}, g_ref, k, 0.2, nullptr, true);
      const ModelFit plain = fit_model(m, base.data, {}, g_ref, LossKind::kNone, 0, nullptr, true);
      ASSERT_TRUE(a.ok && plain.ok);
      // The oracle starts from the plain least-squares fit, not from the answer.
      const CeresOracle o = m == ModelKind::kLinear
                                ? ceres_per_sample_fit<2>(m, base.data, k, 0.2, plain.params)
                                : ceres_per_sample_fit<3>(m, base.data, k, 0.2, plain.params);
      ASSERT_EQ(o.params.size(), a.params.size());
      const std::string what = loss_name(k) + " " + model_name(m);
      for (size_t i = 0; i < a.params.size(); ++i)
        EXPECT_NEAR(a.params[i], o.params[i], 1e-4 * std::sqrt(a.covariance(i, i)))
            << what << " parameter " << i;
      const Eigen::MatrixXd oc = o.covariance * a.residual_variance;
      for (int i = 0; i < oc.rows(); ++i)
        for (int j = 0; j < oc.cols(); ++j)
          EXPECT_NEAR(a.covariance(i, j), oc(i, j), 1e-5 * std::sqrt(oc(i, i) * oc(j, j)))
              << what << " covariance " << i << "," << j;
      // Cross-validation refits stop at Ceres' default tolerances: the same estimate to 5 % of
      // a standard error.
      const ModelFit loose = fit_model(m, base.data, {}, g_ref, k, 0.2, nullptr, false);
      ASSERT_TRUE(loose.ok);
      for (size_t i = 0; i < a.params.size(); ++i)
        EXPECT_NEAR(a.params[i], loose.params[i], 0.05 * std::sqrt(a.covariance(i, i)))
            << what << " refit parameter " << i;
    }
  }
}

// Long fits show progress: one line per candidate model as it is fitted and cross-validated,
// naming the sensor and the model, in the order the candidates are tried.
TEST(Fit, ProgressNamesEachCandidateModel) {
  const SensorSeries s = series_from(generate_record(clean_linear(5)), 0);
  std::vector<std::string> lines;
  FitOptions opt;
  opt.progress = [&](const std::string& m) { lines.push_back(m); };
  const SensorFit f = fit_sensor(s, front_end(), opt);
  ASSERT_EQ(lines.size(), all_models().size());
  for (size_t i = 0; i < lines.size(); ++i) {
    EXPECT_EQ(lines[i].rfind("test_tip: model " + std::to_string(i + 1) + "/", 0), 0u) << lines[i];
    EXPECT_NE(lines[i].find(model_name(all_models()[i])), std::string::npos) << lines[i];
  }
  EXPECT_EQ(f.candidates.size(), lines.size());
}
