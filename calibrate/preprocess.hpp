#pragma once
// Preprocessing of a calibration record (calibrate/README.md, "Preprocessing"):
//  - saturation: codes at ADC full scale (2^bits − 1) or at an amplifier rail (a plateau at the
//    highest code while the force keeps changing) are flagged and never fitted;
//  - loading/unloading branches and cycles: turning points of the tester force with a hysteresis
//    threshold (a zig-zag filter), so noise and holds do not create spurious segments; a cycle
//    starts at each valley;
//  - optional exclusion of the first N (conditioning) cycles.
#include "calibrate/series.hpp"

namespace foldhand::calibrate {

struct PreprocessOptions {
  int skip_cycles = 0;          // conditioning cycles to exclude
  double turn_fraction = 0.05;  // turning-point threshold as a fraction of the force range
  int saturation_code = -1;     // < 0: auto (full scale, or a detected rail)
};

// Fills branch, cycle, saturated, used, saturation_code, cycles. `adc_bits` sets full scale.
void preprocess(SensorSeries& s, int adc_bits, const PreprocessOptions& opt);

// Model-independent quality figures from the labelled data, in % of `full_scale_n`, computed in
// 20 equal ADC-code bins over the used range:
//  - hysteresis: the largest |mean force on loading − mean force on unloading| in a bin;
//  - repeatability: the largest half-range, across cycles, of the per-cycle mean force in a
//    (bin, branch) cell.
// Cells need ≥ 3 samples per branch (per cycle); 0 when no cell qualifies.
double hysteresis_percent_fs(const SensorSeries& s, double full_scale_n);
double repeatability_percent_fs(const SensorSeries& s, double full_scale_n);

}  // namespace foldhand::calibrate
