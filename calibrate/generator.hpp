#pragma once
// Synthetic tensile-test records of a FlexiForce sensor behind the inverting front end, for
// examples, tests and benchmarks (calibrate/README.md, "Example data"). Everything random is drawn
// from `seed`. The sensor model, in conductance G (µS):
//   G_static(F) = s·F_fs·(x + nl·x·(1 − x)),  x = F/F_fs       (slight non-linearity, nl)
//   loading:   G = G_static·(1 − h/2·w),  unloading: G = G_static·(1 + h/2·w),
//              w = 4·y·(1 − y), y = F/F_peak of the cycle   (hysteresis h, loop closed at 0, peak)
//   creep:     under a hold, G grows by c·log10(1 + t_hold/τ) (τ = 0.1 s), relative; the factor
//              stays for the unloading of that cycle
//   |V_out| = G·|V_ref|·R_F + V_os, clipped at the amplifier rail;  code = round(V/V_adc·(2^b − 1)
//              + noise), clamped to 0…2^b − 1 (quantisation, full-scale saturation)
//   spikes:    a fraction of codes displaced by ±U(spike_min, spike_max) counts
//   tester:    force + Gaussian noise (the tester's own resolution)
// The "truth" curve is the static one: F as a function of the code with no hysteresis, creep or
// noise — the curve a calibration should recover (the mean of the branches to first order in h).
#include <cstdint>
#include <string>
#include <vector>

#include "model/hand/hand.hpp"

namespace foldhand::calibrate {

struct GeneratorOptions {
  std::uint64_t seed = 1;
  model::SensorFrontEnd front_end{-1.0, 10e3, 12, 3.3};
  double full_scale_n = 44.48;
  int conditioning_cycles = 3;  // to 110 % FS (saturating), to be skipped
  int cycles = 8;               // measurement cycles, peaks from a fixed pattern
  double rate_n_per_s = 20;
  double hold_s = 3;
  double rest_s = 1.5;
  double sample_rate_hz = 50;
  double sensitivity_us_per_n = 6.74;  // s: G = 300 µS at F_fs, |V_out| ≈ 3 V
  double nonlinearity = 0.04;          // nl
  double hysteresis = 0.06;            // h (≈ h/2 · 100 % FS in force)
  double creep_per_decade = 0.01;      // c
  double amplifier_offset_v = 0.005;   // V_os
  double rail_v = 3.2;                 // amplifier output swing limit
  double tester_noise_n = 0.02;
  double adc_noise_counts = 1.5;
  double spike_fraction = 0;
  double spike_min_counts = 300;
  double spike_max_counts = 900;
};

struct GeneratedRecord {
  std::vector<double> time_s, force_true_n, force_n, adc;
  std::vector<int> branch;  // +1 loading, −1 unloading (holds belong to loading)
  std::vector<char> spike;  // sample carries a spike
};

GeneratedRecord generate_record(const GeneratorOptions& opt);

// The static (generating) curve: force in N for an ADC code (inverse of code(F), by bisection);
// codes below the zero-force code give ≤ 0 by linear extension.
double generator_truth_force_n(const GeneratorOptions& opt, double adc);

// How a log file is laid out (see README "Log formats").
struct LogFormat {
  char delimiter = ',';
  bool decimal_comma = false;
  bool quote_all = false;
  bool units_row = false;             // units in a row under the header instead of in the header
  std::string force_unit = "N";       // N, kN, gf, kgf, lbf
  std::string time_unit = "s";        // s or ms
  std::vector<std::string> preamble;  // lines written before the header
  std::string time_name = "Time", force_name = "Force", adc_name = "ADC";
  std::string unit_brackets = "()";  // "()" or "[]"
};

// Tester log with time, force and one ADC column (single-file log).
std::string format_single_log(const GeneratedRecord& r, const LogFormat& f);

// Writes the example set into `dir` (see README): four single-file logs in different formats, a
// two-stream pair and truth.json (generator options, the truth curve, the pair's offset).
// Returns the files written. Sizes are kept small (sample rate 10 Hz).
std::vector<std::string> write_example_logs(const std::string& dir, std::uint64_t seed,
                                            double sample_rate_hz = 10);

// The two-stream pair: tester log (time, force) and controller log (its own clock, offset by
// `offset_s`, one ADC column per hand sensor, `sensor` being the one under test).
struct TwoStream {
  std::string tester_csv, controller_csv;
};
TwoStream format_two_stream(const GeneratorOptions& opt, const std::vector<std::string>& sensors,
                            const std::string& sensor, double offset_s, double controller_rate_hz);

}  // namespace foldhand::calibrate
