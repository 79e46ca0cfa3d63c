#include "calibrate/preprocess.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace foldhand::calibrate {

namespace {

// Detects an amplifier rail below ADC full scale: the codes within `margin` of the highest code
// seen (margin = max(2, full/512): a few noise widths at 12 bits) are held while the tester force
// changes by more than 2 % of its range. A force plateau (a hold at the largest load) keeps the
// force constant and is not mistaken for a rail. Returns the first saturated code or −1.
int detect_rail(const SensorSeries& s, double force_range, int full) {
  if (s.size() == 0) return -1;
  const double top = *std::max_element(s.adc.begin(), s.adc.end());
  const double margin = std::max(2.0, full / 512.0);
  double fmin = 1e300, fmax = -1e300;
  int count = 0;
  for (size_t i = 0; i < s.size(); ++i)
    if (s.adc[i] >= top - margin) {
      fmin = std::min(fmin, s.force_n[i]);
      fmax = std::max(fmax, s.force_n[i]);
      ++count;
    }
  if (count >= 5 && fmax - fmin > 0.02 * force_range)
    return static_cast<int>(std::floor(top - margin));
  return -1;
}

}  // namespace

void preprocess(SensorSeries& s, int adc_bits, const PreprocessOptions& opt) {
  const size_t n = s.size();
  s.branch.assign(n, kLoadingLabel);
  s.cycle.assign(n, 0);
  s.saturated.assign(n, 0);
  s.used.assign(n, 1);
  if (n == 0) return;
  const int full = (1 << adc_bits) - 1;
  const auto [mn, mx] = std::minmax_element(s.force_n.begin(), s.force_n.end());
  const double range = std::max(*mx - *mn, 1e-12);

  int sat = opt.saturation_code >= 0 ? opt.saturation_code : full;
  if (opt.saturation_code < 0) {
    const int rail = detect_rail(s, range, full);
    if (rail >= 0) sat = std::min(sat, rail);
  }
  s.saturation_code = sat;
  for (size_t i = 0; i < n; ++i) s.saturated[i] = s.adc[i] >= sat;

  // Zig-zag turning points on the force with threshold δ: a peak (valley) is confirmed once the
  // force has fallen (risen) by δ from it.
  const double delta = opt.turn_fraction * range;
  std::vector<size_t> turns{0};
  auto push = [&](size_t i) {
    if (i > turns.back()) turns.push_back(i);
  };
  const std::vector<double>& f = s.force_n;
  int dir = 0;  // +1 rising, −1 falling, 0 undecided
  size_t hi = 0, lo = 0, ext = 0;
  for (size_t i = 1; i < n; ++i) {
    if (dir == 0) {
      if (f[i] > f[hi]) hi = i;
      if (f[i] < f[lo]) lo = i;
      if (f[hi] - f[lo] > delta) {
        if (hi > lo) {
          push(lo);
          dir = 1;
          ext = hi;
        } else {
          push(hi);
          dir = -1;
          ext = lo;
        }
      }
    } else if (dir > 0) {
      if (f[i] > f[ext]) {
        ext = i;
      } else if (f[i] < f[ext] - delta) {
        push(ext);
        dir = -1;
        ext = i;
      }
    } else {
      if (f[i] < f[ext]) {
        ext = i;
      } else if (f[i] > f[ext] + delta) {
        push(ext);
        dir = 1;
        ext = i;
      }
    }
  }
  if (n - 1 > turns.back()) turns.push_back(n - 1);
  // Label the samples between consecutive turning points by the direction of the force change.
  int cyc = 0;
  bool seen_unloading = false;
  for (size_t t = 0; t + 1 < turns.size(); ++t) {
    const size_t a = turns[t], b = turns[t + 1];
    const int br = s.force_n[b] >= s.force_n[a] ? kLoadingLabel : kUnloadingLabel;
    if (br == kLoadingLabel && seen_unloading) {
      ++cyc;
      seen_unloading = false;
    }
    // A leading rest (noise before the first load) is not an unloading branch of a cycle.
    if (br == kUnloadingLabel && std::abs(s.force_n[b] - s.force_n[a]) > delta)
      seen_unloading = true;
    for (size_t i = a; i <= b; ++i) {
      s.branch[i] = br;
      s.cycle[i] = cyc;
    }
  }
  s.cycles = cyc + 1;
  for (size_t i = 0; i < n; ++i) s.used[i] = !s.saturated[i] && s.cycle[i] >= opt.skip_cycles;
}

namespace {

struct Bins {
  double lo, hi;
  int count;
  int of(double adc) const {
    if (hi <= lo) return 0;
    const int b = static_cast<int>((adc - lo) / (hi - lo) * count);
    return std::clamp(b, 0, count - 1);
  }
};

Bins used_bins(const SensorSeries& s) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (size_t i = 0; i < s.size(); ++i)
    if (s.used[i]) {
      lo = std::min(lo, s.adc[i]);
      hi = std::max(hi, s.adc[i]);
    }
  return {lo, hi, 20};
}

struct Acc {
  double sum = 0;
  int n = 0;
};

}  // namespace

double hysteresis_percent_fs(const SensorSeries& s, double full_scale_n) {
  if (full_scale_n <= 0) return 0;
  const Bins bins = used_bins(s);
  std::vector<Acc> load(bins.count), unload(bins.count);
  for (size_t i = 0; i < s.size(); ++i) {
    if (!s.used[i]) continue;
    auto& a = (s.branch[i] > 0 ? load : unload)[bins.of(s.adc[i])];
    a.sum += s.force_n[i];
    ++a.n;
  }
  double worst = 0;
  for (int b = 0; b < bins.count; ++b)
    if (load[b].n >= 3 && unload[b].n >= 3)
      worst = std::max(worst, std::abs(load[b].sum / load[b].n - unload[b].sum / unload[b].n));
  return 100.0 * worst / full_scale_n;
}

double repeatability_percent_fs(const SensorSeries& s, double full_scale_n) {
  if (full_scale_n <= 0) return 0;
  const Bins bins = used_bins(s);
  // (bin, branch) → cycle → mean force
  std::map<std::pair<int, int>, std::map<int, Acc>> cells;
  for (size_t i = 0; i < s.size(); ++i) {
    if (!s.used[i]) continue;
    auto& a = cells[{bins.of(s.adc[i]), s.branch[i]}][s.cycle[i]];
    a.sum += s.force_n[i];
    ++a.n;
  }
  double worst = 0;
  for (const auto& [key, per_cycle] : cells) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    int k = 0;
    for (const auto& [c, a] : per_cycle)
      if (a.n >= 3) {
        const double m = a.sum / a.n;
        lo = std::min(lo, m);
        hi = std::max(hi, m);
        ++k;
      }
    if (k >= 2) worst = std::max(worst, 0.5 * (hi - lo));
  }
  return 100.0 * worst / full_scale_n;
}

}  // namespace foldhand::calibrate
