// Node placement and values of the firmware force table.
//
// Node values: the least-squares piecewise-linear fit to the curve at every integer code of the
// valid range (with the same interpolation weights the firmware uses), which roughly halves the
// maximum error of sampling the curve at the nodes for convex or concave curves. If the fit is
// not monotone (it need not be), the sampled curve is used instead.
#include "firmware_params/force_table.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "model/io/input_error.hpp"

namespace foldhand::firmware {

int32_t interpolate_force_table(const ForceTable& t, int adc) {
  const int a = std::clamp(adc, t.adc_min, t.adc_max);
  const uint32_t d = static_cast<uint32_t>(a - t.adc_min);
  const uint32_t i = d >> t.shift;
  const uint32_t f = d & ((1u << t.shift) - 1u);
  if (i >= static_cast<uint32_t>(t.points - 1)) return t.values_mn[t.points - 1];
  const int32_t v0 = t.values_mn[i];
  const uint32_t step = static_cast<uint32_t>(t.values_mn[i + 1] - v0);
  return v0 + static_cast<int32_t>((step * f) >> t.shift);
}

namespace {

bool monotone(const std::vector<int32_t>& v) {
  for (size_t i = 1; i < v.size(); ++i)
    if (v[i] < v[i - 1]) return false;
  return true;
}

int32_t to_mn(double force_n, const std::string& source, const std::string& key) {
  const double mn = std::round(force_n * 1000.0);
  if (!std::isfinite(mn) || mn > std::numeric_limits<int32_t>::max() - 1.0 ||
      mn < std::numeric_limits<int32_t>::min() + 1.0)
    throw InputError(source, 0, key, "table force does not fit a 32-bit mN value");
  return static_cast<int32_t>(mn);
}

// The table's code range from the calibration: ADC_MIN … ADC_MAX below the saturation code.
ForceTable table_range(const calibrate::SensorCalibration& cal, int points,
                       const std::string& source, const std::string& key) {
  if (points != 17 && points != 33)
    throw InputError(source, 0, "table_points", "expected 17 or 33 table points");
  if (cal.adc_bits < 1 || cal.adc_bits > 16)
    throw InputError(source, 0, key + ".adc.bits",
                     "expected 1…16 bits (the firmware reads codes as uint16_t)");
  const int full_code = (1 << cal.adc_bits) - 1;
  ForceTable t;
  t.points = points;
  t.adc_bits = cal.adc_bits;
  t.adc_saturation = std::min(cal.adc_saturation, full_code + 1);
  t.adc_min = cal.adc_min;
  t.adc_max = std::min(cal.adc_max, t.adc_saturation - 1);
  if (t.adc_min < 0 || t.adc_min >= t.adc_max)
    throw InputError(source, 0, key + ".adc",
                     "expected 0 ≤ min < max and max below the saturation code (got min " +
                         std::to_string(cal.adc_min) + ", max " + std::to_string(cal.adc_max) +
                         ", saturation " + std::to_string(cal.adc_saturation) + ")");
  if (!(cal.full_scale_n > 0))
    throw InputError(source, 0, key + ".full_scale_n", "expected a positive full scale");
  return t;
}

// The curve at every code of the valid range; it must be finite and non-decreasing there.
std::vector<double> curve_over_range(const calibrate::SensorCalibration& cal, ForceTable& t,
                                     const std::string& source, const std::string& key) {
  const int n_codes = t.adc_max - t.adc_min + 1;
  std::vector<double> f(n_codes);
  for (int k = 0; k < n_codes; ++k) {
    f[k] = cal.force_n(t.adc_min + k);
    if (!std::isfinite(f[k]))
      throw InputError(source, 0, key + ".parameters",
                       "the curve is not finite at ADC code " + std::to_string(t.adc_min + k));
    if (k == 0) t.curve_at_adc_min_n = f[0];
    if (k > 0 && f[k] < f[k - 1] - 1e-12 * cal.full_scale_n)
      throw InputError(source, 0, key + ".parameters",
                       "the curve is not monotone: force falls from " + std::to_string(f[k - 1]) +
                           " N at code " + std::to_string(t.adc_min + k - 1) + " to " +
                           std::to_string(f[k]) + " N at code " + std::to_string(t.adc_min + k) +
                           " (expected non-decreasing over the valid range)");
  }
  return f;
}

// No negative force reaches the firmware. Where the fitted curve starts below 0 N (its
// intercept), ADC_MIN is raised to the first code with a non-negative force: lower codes are
// clamped to it, so they read at most one count's force step above 0, and the table holds no
// kink at the zero crossing (clamping the curve inside the first cell would cost ~0.5 % FS).
void raise_min_past_zero(ForceTable& t, std::vector<double>& f, const std::string& source,
                         const std::string& key) {
  if (f[0] >= 0) return;
  const int n_codes = static_cast<int>(f.size());
  int k0 = 0;
  while (k0 < n_codes && f[k0] < 0) ++k0;
  if (k0 >= n_codes - 1)
    throw InputError(source, 0, key + ".parameters",
                     "the curve is below 0 N over (almost) the whole valid range");
  t.clamped_below_zero = true;
  t.adc_min += k0;
  t.zero_until_code = t.adc_min;
  f.erase(f.begin(), f.begin() + k0);
}

// Sampled values: the curve at nodes inside the range; nodes past adc_max continue the last
// in-range segment linearly (never evaluated outside the valid range, so never extrapolating
// the fit itself).
std::vector<double> sampled_nodes(const ForceTable& t, const std::vector<double>& f) {
  const int step = 1 << t.shift;
  const int n_codes = static_cast<int>(f.size());
  std::vector<double> sampled(t.points);
  int last_in = 0;
  for (int i = 0; i < t.points; ++i) {
    const int x = t.adc_min + i * step;
    if (x <= t.adc_max) {
      sampled[i] = f[x - t.adc_min];
      last_in = i;
    }
  }
  const int x_last = t.adc_min + last_in * step;
  for (int i = last_in + 1; i < t.points; ++i) {
    const int x = t.adc_min + i * step;
    const double slope = (f[n_codes - 1] - sampled[last_in]) / (t.adc_max - x_last);
    sampled[i] = sampled[last_in] + slope * (x - x_last);
  }
  return sampled;
}

// Least squares over the nodes the valid codes touch (the last code may sit exactly on a node),
// with the firmware's interpolation weights. False when the solve is not finite.
bool least_squares_nodes(const ForceTable& t, const std::vector<double>& f,
                         const std::vector<double>& sampled, std::vector<double>& fitted) {
  const int step = 1 << t.shift;
  const int n_codes = static_cast<int>(f.size());
  const int points = t.points;
  const int used = std::min(points, (t.adc_max - t.adc_min) / step + 2);
  Eigen::MatrixXd ata = Eigen::MatrixXd::Zero(used, used);
  Eigen::VectorXd atb = Eigen::VectorXd::Zero(used);
  for (int k = 0; k < n_codes; ++k) {
    const int i = std::min(k >> t.shift, used - 1);
    const double w = (k >> t.shift) >= used - 1 ? 0.0 : double(k & (step - 1)) / step;
    ata(i, i) += (1 - w) * (1 - w);
    atb(i) += (1 - w) * f[k];
    if (w > 0) {
      ata(i + 1, i + 1) += w * w;
      ata(i, i + 1) += w * (1 - w);
      ata(i + 1, i) += w * (1 - w);
      atb(i + 1) += w * f[k];
    }
  }
  fitted = sampled;
  bool fit_ok = true;
  // A node that no code weighs (only possible at the far end) keeps its sampled value.
  for (int i = 0; i < used; ++i) {
    if (ata(i, i) <= 0) {
      ata.row(i).setZero();
      ata.col(i).setZero();
      ata(i, i) = 1;
      atb(i) = sampled[i];
    }
  }
  const Eigen::VectorXd x = ata.ldlt().solve(atb);
  for (int i = 0; i < used; ++i) {
    if (!std::isfinite(x(i))) fit_ok = false;
    fitted[i] = x(i);
  }
  for (int i = used; i < points; ++i)
    fitted[i] = fitted[used - 1] + (fitted[used - 1] - fitted[used - 2]) * (i - used + 1);
  return fit_ok;
}

// A least-squares node may undershoot the 0 N clamp; clamping a monotone table stays monotone.
std::vector<int32_t> to_table(const std::vector<double>& v, const std::string& source,
                              const std::string& key) {
  std::vector<int32_t> out(v.size());
  for (size_t i = 0; i < v.size(); ++i) out[i] = std::max<int32_t>(0, to_mn(v[i], source, key));
  return out;
}

// The table's largest error over the calibration's whole valid range (from `cal_min`), against
// the curve clamped at 0 N.
void measure(ForceTable& tt, const std::vector<double>& full_curve, int cal_min,
             double full_scale_n) {
  tt.max_error_n = 0;
  tt.worst_code = cal_min;
  for (size_t k = 0; k < full_curve.size(); ++k) {
    const int code = cal_min + static_cast<int>(k);
    const double e =
        std::abs(interpolate_force_table(tt, code) / 1000.0 - std::max(0.0, full_curve[k]));
    if (e > tt.max_error_n) {
      tt.max_error_n = e;
      tt.worst_code = code;
    }
  }
  tt.max_error_percent_fs = 100.0 * tt.max_error_n / full_scale_n;
}

}  // namespace

ForceTable build_force_table(const calibrate::SensorCalibration& cal, int points,
                             const std::string& source) {
  const std::string key = "sensors[" + cal.sensor + "]";
  ForceTable t = table_range(cal, points, source, key);
  const int cal_min = t.adc_min;
  std::vector<double> f = curve_over_range(cal, t, source, key);
  const std::vector<double> full_curve = f;
  raise_min_past_zero(t, f, source, key);

  // Smallest spacing 2^shift whose points−1 cells cover the valid range.
  const int cells = points - 1;
  while (t.adc_min + cells * (1 << t.shift) < t.adc_max) ++t.shift;
  const int step = 1 << t.shift;
  const std::vector<double> sampled = sampled_nodes(t, f);
  std::vector<double> fitted;
  const bool fit_ok = least_squares_nodes(t, f, sampled, fitted);

  ForceTable best = t;
  best.values_mn = to_table(sampled, source, key);
  if (!monotone(best.values_mn))
    throw InputError(source, 0, key + ".parameters", "the sampled table is not monotone");
  measure(best, full_curve, cal_min, cal.full_scale_n);
  if (fit_ok) {
    ForceTable ls = t;
    ls.values_mn = to_table(fitted, source, key);
    ls.least_squares = true;
    if (monotone(ls.values_mn)) {
      measure(ls, full_curve, cal_min, cal.full_scale_n);
      if (ls.max_error_n < best.max_error_n) best = ls;
    }
  }
  // The firmware multiplies a cell's step (≥ 0, the table is monotone) by a fraction below
  // 2^shift in 32-bit unsigned arithmetic.
  for (int i = 0; i + 1 < points; ++i) {
    const uint64_t d = static_cast<uint64_t>(int64_t(best.values_mn[i + 1]) - best.values_mn[i]);
    if (d * static_cast<uint64_t>(step - 1) > std::numeric_limits<uint32_t>::max())
      throw InputError(source, 0, key + ".parameters",
                       "a table cell spans " + std::to_string(d) +
                           " mN: its interpolation product overflows 32 bits");
  }
  return best;
}

}  // namespace foldhand::firmware
