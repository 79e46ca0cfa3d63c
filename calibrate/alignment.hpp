#pragma once
// Two-stream logs: the tester (time, force) and the controller (time, ADC) run on separate clocks.
// The offset is estimated by cross-correlating the two signals on a common uniform grid (FFT over
// all lags whose overlap is at least half the shorter record, or within ±max_offset_s), refined to
// sub-sample precision by a parabola through the peak. Its uncertainty is the standard deviation
// of the peak position over a moving-block bootstrap: the reference grid is cut into `blocks`
// contiguous blocks, each block's contribution to the correlation near the peak is computed once,
// and `replicates` resamples of blocks (with replacement, seeded) are re-peaked.
#include <cstdint>
#include <vector>

namespace foldhand::calibrate {

struct AlignmentOptions {
  double max_offset_s = 0;  // 0: any offset with ≥ 50 % overlap
  int blocks = 20;
  int replicates = 200;
  std::uint64_t seed = 1;
};

struct Alignment {
  double offset_s = 0;  // t_signal = t_reference + offset_s for the same physical instant
  double sigma_s = 0;   // block-bootstrap standard deviation
  double peak_correlation = 0;
  double grid_dt_s = 0;
};

// `reference` = tester force at t_ref; `signal` = controller ADC at t_sig. Both times strictly
// increasing. Throws std::invalid_argument when the records are too short or do not overlap.
Alignment estimate_offset(const std::vector<double>& t_ref, const std::vector<double>& reference,
                          const std::vector<double>& t_sig, const std::vector<double>& signal,
                          const AlignmentOptions& opt);

// Linear interpolation of (t, x) at tq; tq outside [t.front(), t.back()] gives NaN.
std::vector<double> interpolate(const std::vector<double>& t, const std::vector<double>& x,
                                const std::vector<double>& tq);

}  // namespace foldhand::calibrate
