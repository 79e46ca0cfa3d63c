#pragma once
// The calibration curves, written once and templated on the scalar so that the same code runs in
// double (force_n, reports) and in ceres::Jet (autodiff cost functors, covariance propagation).
//
// Every model maps the sensor conductance G = 1/R_S, in microsiemens, to force in N. G follows from
// the ADC code through the inverting front end (model/hand/hand.hpp SensorFrontEnd):
//   |V_out| = |V_ref|·R_F/R_S,  code = |V_out|/V_adc_ref·(2^bits − 1)
//   ⇒ G = code·V_adc_ref/((2^bits − 1)·|V_ref|·R_F).
// "Natural" parameters (stored in the calibration JSON) are in G units. The fitter works in
// "internal" parameters θ: positive coefficients are exp(θ) (positivity by reparameterisation, not
// bounds, so the covariance stays defined), and the conductance is normalised by g_ref (the
// conductance at ADC full code) so that all θ are O(1).
#include <ceres/jet.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace foldhand::calibrate {

enum class ModelKind { kLinear, kPower, kPoly2, kPoly3, kHysteresis };

inline constexpr int kMaxParameters = 5;

inline const std::vector<ModelKind>& all_models() {
  static const std::vector<ModelKind> v{ModelKind::kLinear, ModelKind::kPower, ModelKind::kPoly2,
                                        ModelKind::kPoly3, ModelKind::kHysteresis};
  return v;
}

inline std::string model_name(ModelKind k) {
  switch (k) {
    case ModelKind::kLinear:
      return "linear";
    case ModelKind::kPower:
      return "power";
    case ModelKind::kPoly2:
      return "poly2";
    case ModelKind::kPoly3:
      return "poly3";
    case ModelKind::kHysteresis:
      return "hysteresis";
  }
  return "?";
}

// Throws std::invalid_argument for an unknown name.
inline ModelKind model_from_name(const std::string& s) {
  for (ModelKind k : all_models())
    if (model_name(k) == s) return k;
  throw std::invalid_argument("unknown model '" + s +
                              "' (expected linear, power, poly2, poly3 or hysteresis)");
}

inline int parameter_count(ModelKind k) {
  switch (k) {
    case ModelKind::kLinear:
      return 2;
    case ModelKind::kPower:
      return 2;
    case ModelKind::kPoly2:
      return 3;
    case ModelKind::kPoly3:
      return 4;
    case ModelKind::kHysteresis:
      return 5;
  }
  return 0;
}

// Names of the natural parameters, units in the names (uS = microsiemens).
inline std::vector<std::string> parameter_names(ModelKind k) {
  switch (k) {
    case ModelKind::kLinear:
      return {"a_n_per_us", "c_n"};
    case ModelKind::kPower:
      return {"a_n_per_us_pow_b", "b"};
    case ModelKind::kPoly2:
      return {"p0_n", "p1_n_per_us", "p2_n_per_us2"};
    case ModelKind::kPoly3:
      return {"p0_n", "p1_n_per_us", "p2_n_per_us2", "p3_n_per_us3"};
    case ModelKind::kHysteresis:
      return {"c_n", "a_load_n_per_us", "b_load_n_per_us2", "a_unload_n_per_us",
              "b_unload_n_per_us2"};
  }
  return {};
}

// Branch of a sample for the hysteresis model: +1 loading, −1 unloading, 0 the mean of both.
enum Branch : int { kUnloading = -1, kMeanBranch = 0, kLoading = 1 };

// Force in N from natural parameters `p` at conductance `g_us` (µS).
//  linear:     F = a·G + c            (a > 0; c absorbs preload and amplifier offset)
//  power:      F = a·G^b              (a, b > 0; through the origin)
//  poly2/3:    F = Σ p_k·G^k
//  hysteresis: F = c + a_β·G + b_β·G² on branch β ∈ {load, unload} (a_β > 0, c shared: both
//              branches meet at zero load); the mean branch averages the two.
template <typename T>
T model_force(ModelKind k, const T* p, double g_us, int branch) {
  using std::exp;
  using std::log;
  switch (k) {
    case ModelKind::kLinear:
      return p[0] * g_us + p[1];
    case ModelKind::kPower: {
      // G ≤ 0 only for code 0; pow(0, Jet) has no usable derivative, and the force there is 0.
      if (g_us <= 0) return T(0.0);
      return p[0] * exp(p[1] * log(g_us));
    }
    case ModelKind::kPoly2:
      return p[0] + g_us * (p[1] + g_us * p[2]);
    case ModelKind::kPoly3:
      return p[0] + g_us * (p[1] + g_us * (p[2] + g_us * p[3]));
    case ModelKind::kHysteresis: {
      const T load = p[1] * g_us + p[2] * (g_us * g_us);
      const T unload = p[3] * g_us + p[4] * (g_us * g_us);
      if (branch > 0) return p[0] + load;
      if (branch < 0) return p[0] + unload;
      return p[0] + T(0.5) * (load + unload);
    }
  }
  return T(0.0);
}

// Internal θ → natural p. g_ref (µS) normalises the conductance: the internal model is the natural
// one written in u = G/g_ref.
template <typename T>
void internal_to_natural(ModelKind k, const T* th, double g_ref, T* p) {
  using std::exp;
  using std::log;
  switch (k) {
    case ModelKind::kLinear:
      p[0] = exp(th[0]) / g_ref;
      p[1] = th[1];
      return;
    case ModelKind::kPower:
      p[1] = exp(th[1]);
      p[0] = exp(th[0] - p[1] * log(g_ref));
      return;
    case ModelKind::kPoly2:
    case ModelKind::kPoly3: {
      double s = 1.0;
      for (int i = 0; i < parameter_count(k); ++i, s *= g_ref) p[i] = th[i] / s;
      return;
    }
    case ModelKind::kHysteresis:
      p[0] = th[0];
      p[1] = exp(th[1]) / g_ref;
      p[2] = th[2] / (g_ref * g_ref);
      p[3] = exp(th[3]) / g_ref;
      p[4] = th[4] / (g_ref * g_ref);
      return;
  }
}

// Natural p → internal θ (inverse of internal_to_natural; p's positive entries must be > 0).
inline std::vector<double> natural_to_internal(ModelKind k, const std::vector<double>& p,
                                               double g_ref) {
  std::vector<double> th(p.size());
  switch (k) {
    case ModelKind::kLinear:
      th[0] = std::log(p[0] * g_ref);
      th[1] = p[1];
      break;
    case ModelKind::kPower:
      th[1] = std::log(p[1]);
      th[0] = std::log(p[0]) + p[1] * std::log(g_ref);
      break;
    case ModelKind::kPoly2:
    case ModelKind::kPoly3: {
      double s = 1.0;
      for (size_t i = 0; i < p.size(); ++i, s *= g_ref) th[i] = p[i] * s;
      break;
    }
    case ModelKind::kHysteresis:
      th[0] = p[0];
      th[1] = std::log(p[1] * g_ref);
      th[2] = p[2] * g_ref * g_ref;
      th[3] = std::log(p[3] * g_ref);
      th[4] = p[4] * g_ref * g_ref;
      break;
  }
  return th;
}

}  // namespace foldhand::calibrate
