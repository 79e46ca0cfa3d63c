#include "calibrate/alignment.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <stdexcept>
#include <unsupported/Eigen/FFT>

namespace foldhand::calibrate {

std::vector<double> interpolate(const std::vector<double>& t, const std::vector<double>& x,
                                const std::vector<double>& tq) {
  std::vector<double> out(tq.size(), std::numeric_limits<double>::quiet_NaN());
  if (t.empty()) return out;
  size_t j = 0;
  for (size_t i = 0; i < tq.size(); ++i) {
    const double q = tq[i];
    if (q < t.front() || q > t.back()) continue;
    // tq is usually increasing: continue from the last bracket, restart when it is not.
    if (j >= t.size() || t[j] > q) j = 0;
    while (j + 1 < t.size() && t[j + 1] < q) ++j;
    if (j + 1 >= t.size()) {
      out[i] = x.back();
      continue;
    }
    const double w = (t[j + 1] - t[j]) > 0 ? (q - t[j]) / (t[j + 1] - t[j]) : 0.0;
    out[i] = x[j] + w * (x[j + 1] - x[j]);
  }
  return out;
}

namespace {

double median_step(const std::vector<double>& t) {
  std::vector<double> d;
  for (size_t i = 1; i < t.size(); ++i) d.push_back(t[i] - t[i - 1]);
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

std::vector<double> on_grid(const std::vector<double>& t, const std::vector<double>& x, double t0,
                            double dt, size_t n) {
  std::vector<double> tq(n);
  for (size_t k = 0; k < n; ++k) tq[k] = t0 + dt * static_cast<double>(k);
  std::vector<double> v = interpolate(t, x, tq);
  // Standardise: the peak of the mean product is then the correlation coefficient.
  double mean = 0;
  for (double a : v) mean += a;
  mean /= static_cast<double>(n);
  double var = 0;
  for (double& a : v) {
    a -= mean;
    var += a * a;
  }
  const double sd = std::sqrt(var / static_cast<double>(n));
  if (!(sd > 0)) throw std::invalid_argument("a log to align is constant: nothing to correlate");
  for (double& a : v) a /= sd;
  return v;
}

// Sub-sample peak of three equally spaced values (parabola through them), in samples from the
// middle one.
double parabolic(double cm, double c0, double cp) {
  const double den = cm - 2 * c0 + cp;
  if (!(den < 0)) return 0;
  return std::clamp(0.5 * (cm - cp) / den, -0.5, 0.5);
}

}  // namespace

Alignment estimate_offset(const std::vector<double>& t_ref, const std::vector<double>& reference,
                          const std::vector<double>& t_sig, const std::vector<double>& signal,
                          const AlignmentOptions& opt) {
  if (t_ref.size() < 16 || t_sig.size() < 16)
    throw std::invalid_argument("logs too short to align (need ≥ 16 samples each)");
  const double dt = std::max(median_step(t_ref), median_step(t_sig));
  const size_t nx = static_cast<size_t>(std::floor((t_ref.back() - t_ref.front()) / dt)) + 1;
  const size_t ny = static_cast<size_t>(std::floor((t_sig.back() - t_sig.front()) / dt)) + 1;
  const std::vector<double> x = on_grid(t_ref, reference, t_ref.front(), dt, nx);
  const std::vector<double> y = on_grid(t_sig, signal, t_sig.front(), dt, ny);
  const double base = t_sig.front() - t_ref.front();  // offset at lag 0
  // Lag m pairs x_k with y_{k+m}: t_sig0 + (k+m)·dt = t_ref0 + k·dt + offset ⇒ offset = base +
  // m·dt.
  const long lo = -static_cast<long>(nx) + 1, hi = static_cast<long>(ny) - 1;
  const size_t nfft = [&] {
    size_t p = 1;
    while (p < nx + ny) p <<= 1;
    return p;
  }();
  Eigen::FFT<double> fft;
  std::vector<double> xp(nfft, 0.0), yp(nfft, 0.0);
  std::copy(x.begin(), x.end(), xp.begin());
  std::copy(y.begin(), y.end(), yp.begin());
  std::vector<std::complex<double>> X, Y;
  fft.fwd(X, xp);
  fft.fwd(Y, yp);
  for (size_t i = 0; i < X.size(); ++i) X[i] = std::conj(X[i]) * Y[i];
  std::vector<double> r;
  fft.inv(r, X);  // r[m mod nfft] = Σ_k x_k y_{k+m}
  const double min_overlap = 0.5 * static_cast<double>(std::min(nx, ny));
  auto overlap = [&](long m) {
    const long a = std::max(0L, -m), b = std::min(static_cast<long>(nx), static_cast<long>(ny) - m);
    return std::max(0L, b - a);
  };
  auto corr = [&](long m) {
    const long o = overlap(m);
    const size_t idx = static_cast<size_t>((m % static_cast<long>(nfft) + static_cast<long>(nfft)) %
                                           static_cast<long>(nfft));
    return o > 0 ? r[idx] / static_cast<double>(o) : 0.0;
  };
  long best = 0;
  double best_c = -std::numeric_limits<double>::infinity();
  for (long m = lo; m <= hi; ++m) {
    if (overlap(m) < min_overlap) continue;
    if (opt.max_offset_s > 0 && std::abs(base + m * dt) > opt.max_offset_s) continue;
    const double c = corr(m);
    if (c > best_c) {
      best_c = c;
      best = m;
    }
  }
  if (!std::isfinite(best_c))
    throw std::invalid_argument("the logs do not overlap in time by at least half the shorter one");
  Alignment out;
  out.grid_dt_s = dt;
  out.peak_correlation = best_c;
  out.offset_s = base + (best + parabolic(corr(best - 1), best_c, corr(best + 1))) * dt;

  // Block bootstrap near the peak: block b's products at lags best−W…best+W.
  const int W = 8;
  const int B = std::max(4, opt.blocks);
  const size_t L = 2 * W + 1;
  std::vector<std::vector<double>> sum(B, std::vector<double>(L, 0.0));
  std::vector<std::vector<double>> cnt(B, std::vector<double>(L, 0.0));
  for (int b = 0; b < B; ++b) {
    const size_t k0 = nx * b / B, k1 = nx * (b + 1) / B;
    for (size_t l = 0; l < L; ++l) {
      const long m = best - W + static_cast<long>(l);
      for (size_t k = k0; k < k1; ++k) {
        const long j = static_cast<long>(k) + m;
        if (j < 0 || j >= static_cast<long>(ny)) continue;
        sum[b][l] += x[k] * y[j];
        cnt[b][l] += 1;
      }
    }
  }
  std::mt19937_64 rng(opt.seed);
  std::uniform_int_distribution<int> pick(0, B - 1);
  double s1 = 0, s2 = 0;
  int reps = 0;
  std::vector<double> c(L);
  for (int rep = 0; rep < opt.replicates; ++rep) {
    std::vector<double> S(L, 0.0), C(L, 0.0);
    for (int b = 0; b < B; ++b) {
      const int q = pick(rng);
      for (size_t l = 0; l < L; ++l) {
        S[l] += sum[q][l];
        C[l] += cnt[q][l];
      }
    }
    for (size_t l = 0; l < L; ++l) c[l] = C[l] > 0 ? S[l] / C[l] : -1e300;
    size_t pk = 1;
    for (size_t l = 1; l + 1 < L; ++l)
      if (c[l] > c[pk]) pk = l;
    const double off =
        base + (best - W + static_cast<long>(pk) + parabolic(c[pk - 1], c[pk], c[pk + 1])) * dt;
    s1 += off;
    s2 += off * off;
    ++reps;
  }
  if (reps > 1) {
    const double mean = s1 / reps;
    out.sigma_s = std::sqrt(std::max(0.0, (s2 - reps * mean * mean) / (reps - 1)));
  }
  return out;
}

}  // namespace foldhand::calibrate
