#include "calibrate/generator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>

#include "calibrate/alignment.hpp"
#include "calibrate/log_reader.hpp"
#include "model/io/atomic_file.hpp"
#include "model/io/text_format.hpp"
#include "model/io/version.hpp"

namespace foldhand::calibrate {

namespace {

// Peaks of the measurement cycles as fractions of full scale (a fixed, varied pattern).
constexpr double kPeaks[] = {1.0, 0.5, 0.75, 0.95, 0.3, 0.85, 0.6, 1.0};

double g_static(const GeneratorOptions& o, double f) {
  const double x = f / o.full_scale_n;
  return o.sensitivity_us_per_n * o.full_scale_n * (x + o.nonlinearity * x * (1.0 - x));
}

double full_code(const GeneratorOptions& o) {
  return std::ldexp(1.0, o.front_end.adc_bits) - 1.0;
}

// Ideal (noise-free, unclipped) code for conductance g (µS).
double code_of_g(const GeneratorOptions& o, double g) {
  const double v = g * 1e-6 * std::abs(o.front_end.v_ref_v) * o.front_end.feedback_resistance_ohm +
                   o.amplifier_offset_v;
  return v / o.front_end.adc_reference_v * full_code(o);
}

// Deterministic Gaussian and uniform draws (std::normal_distribution is implementation-defined).
struct Rng {
  std::mt19937_64 eng;
  explicit Rng(std::uint64_t s) : eng(s) {}
  double uniform() { return (static_cast<double>(eng() >> 11) + 0.5) * 0x1.0p-53; }
  double normal() {
    const double u1 = uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
};

}  // namespace

GeneratedRecord generate_record(const GeneratorOptions& o) {
  GeneratedRecord r;
  Rng rng(o.seed);
  const double dt = 1.0 / o.sample_rate_hz;
  // Force profile: list of (peak) per cycle; each cycle ramp up, hold, ramp down, rest.
  std::vector<double> peaks;
  for (int i = 0; i < o.conditioning_cycles; ++i) peaks.push_back(1.10 * o.full_scale_n);
  for (int i = 0; i < o.cycles; ++i) peaks.push_back(kPeaks[i % 8] * o.full_scale_n);
  double t = 0;
  auto emit = [&](double f, int branch, double peak, double creep) {
    const double y = peak > 0 ? std::clamp(f / peak, 0.0, 1.0) : 0.0;
    const double w = 4.0 * y * (1.0 - y);
    double g = g_static(o, f) * (1.0 + (branch > 0 ? -0.5 : 0.5) * o.hysteresis * w);
    g *= 1.0 + creep;
    double v = g * 1e-6 * std::abs(o.front_end.v_ref_v) * o.front_end.feedback_resistance_ohm +
               o.amplifier_offset_v;
    v = std::min(v, o.rail_v);
    double code =
        v / o.front_end.adc_reference_v * full_code(o) + o.adc_noise_counts * rng.normal();
    bool spike = false;
    if (o.spike_fraction > 0 && rng.uniform() < o.spike_fraction) {
      const double mag =
          o.spike_min_counts + (o.spike_max_counts - o.spike_min_counts) * rng.uniform();
      code += rng.uniform() < 0.5 ? -mag : mag;
      spike = true;
    }
    code = std::clamp(std::round(code), 0.0, full_code(o));
    r.time_s.push_back(t);
    r.force_true_n.push_back(f);
    r.force_n.push_back(f + o.tester_noise_n * rng.normal());
    r.adc.push_back(code);
    r.branch.push_back(branch);
    r.spike.push_back(spike);
    t += dt;
  };
  for (double s = 0; s < o.rest_s; s += dt) emit(0, 1, 0, 0);
  for (double peak : peaks) {
    const double ramp = peak / o.rate_n_per_s;
    for (double s = 0; s < ramp; s += dt) emit(o.rate_n_per_s * s, 1, peak, 0);
    double creep = 0;
    for (double s = 0; s < o.hold_s; s += dt) {
      creep = o.creep_per_decade * std::log10(1.0 + s / 0.1);
      emit(peak, 1, peak, creep);
    }
    for (double s = 0; s < ramp; s += dt) emit(peak - o.rate_n_per_s * s, -1, peak, creep);
    for (double s = 0; s < o.rest_s; s += dt) emit(0, -1, peak, 0);
  }
  return r;
}

double generator_truth_force_n(const GeneratorOptions& o, double adc) {
  const double c0 = code_of_g(o, 0.0);
  const double fmax = 2.0 * o.full_scale_n;
  if (adc <= c0) {
    const double slope =
        o.full_scale_n * 1e-3 / (code_of_g(o, g_static(o, o.full_scale_n * 1e-3)) - c0);
    return (adc - c0) * slope;
  }
  double lo = 0, hi = fmax;
  for (int i = 0; i < 200 && hi - lo > 1e-12; ++i) {
    const double mid = 0.5 * (lo + hi);
    (code_of_g(o, g_static(o, mid)) < adc ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

namespace {

std::string fmt(double v, int decimals, bool decimal_comma) {
  std::string s = io::fmt("%.*f", decimals, v);
  if (decimal_comma) std::replace(s.begin(), s.end(), '.', ',');
  return s;
}

std::string field(const std::string& s, const LogFormat& f) {
  return f.quote_all ? "\"" + s + "\"" : s;
}

std::string unit_text(const std::string& u, const LogFormat& f) {
  return std::string(1, f.unit_brackets[0]) + u + f.unit_brackets[1];
}

}  // namespace

std::string format_single_log(const GeneratedRecord& r, const LogFormat& f) {
  std::string out;
  for (const auto& p : f.preamble) out += p + "\n";
  const char d = f.delimiter;
  const double kf = 1.0 / force_unit_to_n(f.force_unit);
  const double kt = 1.0 / time_unit_to_s(f.time_unit);
  if (f.units_row) {
    out += field(f.time_name, f) + d + field(f.force_name, f) + d + field(f.adc_name, f) + "\n";
    out += field(unit_text(f.time_unit, f), f) + d + field(unit_text(f.force_unit, f), f) + d +
           field(unit_text("counts", f), f) + "\n";
  } else {
    out += field(f.time_name + " " + unit_text(f.time_unit, f), f) + d +
           field(f.force_name + " " + unit_text(f.force_unit, f), f) + d + field(f.adc_name, f) +
           "\n";
  }
  // Enough decimals for the tester's 0.02 N resolution in any unit.
  const int fdec = f.force_unit == "kN" ? 6 : (f.force_unit == "gf" ? 1 : 4);
  const int tdec = f.time_unit == "ms" ? 1 : 4;
  for (size_t i = 0; i < r.time_s.size(); ++i) {
    out += field(fmt(r.time_s[i] * kt, tdec, f.decimal_comma), f) + d +
           field(fmt(r.force_n[i] * kf, fdec, f.decimal_comma), f) + d +
           field(fmt(r.adc[i], 0, false), f) + "\n";
  }
  return out;
}

TwoStream format_two_stream(const GeneratorOptions& o, const std::vector<std::string>& sensors,
                            const std::string& sensor, double offset_s, double controller_rate_hz) {
  const GeneratedRecord rec = generate_record(o);
  TwoStream ts;
  ts.tester_csv = "Time (s),Force (N)\n";
  for (size_t i = 0; i < rec.time_s.size(); ++i)
    ts.tester_csv += fmt(rec.time_s[i], 4, false) + "," + fmt(rec.force_n[i], 4, false) + "\n";
  // The controller samples at its own rate and starts 2 s before the tester, on its own clock:
  // t_controller = t_tester + offset_s. Its code for the sensor under test is the generated code
  // at the nearest earlier generator sample (the ADC holds the last conversion).
  Rng rng(o.seed ^ 0x9E3779B97F4A7C15ULL);
  ts.controller_csv = "Time (ms)";
  for (const auto& s : sensors) ts.controller_csv += "," + s;
  ts.controller_csv += "\n";
  const double t_end = rec.time_s.back() + 2.0;
  const double idle = code_of_g(o, 0.0);
  const double dtg = rec.time_s.size() > 1 ? rec.time_s[1] - rec.time_s[0] : 1.0;
  const long count = static_cast<long>(std::floor((t_end + 2.0) * controller_rate_hz)) + 1;
  for (long kc = 0; kc < count; ++kc) {
    const double tt = -2.0 + static_cast<double>(kc) / controller_rate_hz;
    const double tc = tt + offset_s;
    ts.controller_csv += fmt(tc * 1000.0, 1, false);
    for (const auto& s : sensors) {
      double code;
      if (s == sensor && tt >= 0 && tt <= rec.time_s.back()) {
        // 1e-9: a controller instant that coincides with a generator sample takes that sample.
        const size_t i =
            std::min(rec.adc.size() - 1, static_cast<size_t>(std::floor(tt / dtg + 1e-9)));
        code = rec.adc[i];
      } else {
        code = std::clamp(std::round(idle + o.adc_noise_counts * rng.normal()), 0.0, full_code(o));
      }
      ts.controller_csv += "," + fmt(code, 0, false);
    }
    ts.controller_csv += "\n";
  }
  return ts;
}

std::vector<std::string> write_example_logs(const std::string& dir, std::uint64_t seed,
                                            double sample_rate_hz) {
  io::make_directories(dir);
  std::vector<std::string> files;
  GeneratorOptions base;
  base.sample_rate_hz = sample_rate_hz;
  auto put = [&](const std::string& name, const std::string& text) {
    const std::string path = dir + "/" + name;
    io::write_file_atomic(path, text);
    files.push_back(path);
  };
  struct Spec {
    const char* file;
    LogFormat fmt;
  };
  std::vector<Spec> specs;
  {
    LogFormat f;
    f.preamble = {"\"Results Table 1\"", ""};
    specs.push_back({"instron_n_comma.csv", f});
  }
  {
    LogFormat f;
    f.delimiter = ';';
    f.decimal_comma = true;
    f.force_unit = "kgf";
    f.unit_brackets = "[]";
    f.time_name = "Zeit";
    f.force_name = "Load";
    f.preamble = {"# Zwick testXpert export, decimal comma"};
    specs.push_back({"zwick_kgf_semicolon.csv", f});
  }
  {
    LogFormat f;
    f.delimiter = '\t';
    f.units_row = true;
    f.force_unit = "kN";
    f.adc_name = "Raw";
    specs.push_back({"tester_kn_units_row.tsv", f});
  }
  {
    LogFormat f;
    f.quote_all = true;
    f.force_unit = "lbf";
    f.time_unit = "ms";
    f.adc_name = "adc";
    specs.push_back({"quoted_lbf_ms.csv", f});
  }
  for (size_t i = 0; i < specs.size(); ++i) {
    GeneratorOptions o = base;
    o.seed = seed + i;
    put(specs[i].file, format_single_log(generate_record(o), specs[i].fmt));
  }
  GeneratorOptions o = base;
  o.seed = seed + 100;
  const std::vector<std::string> sensors{"thumb_tip", "index_tip", "middle_tip", "ring_tip",
                                         "little_tip"};
  const double offset = 7.35;
  const TwoStream ts = format_two_stream(o, sensors, "index_tip", offset, sample_rate_hz);
  put("pair_tester.csv", ts.tester_csv);
  put("pair_controller.csv", ts.controller_csv);

  nlohmann::ordered_json truth;
  truth["generator"] = "foldhand calibrate generate";
  truth["tool_version"] = kVersion;
  truth["seed"] = seed;
  truth["sample_rate_hz"] = sample_rate_hz;
  truth["full_scale_n"] = base.full_scale_n;
  truth["sensitivity_us_per_n"] = base.sensitivity_us_per_n;
  truth["nonlinearity"] = base.nonlinearity;
  truth["hysteresis"] = base.hysteresis;
  truth["creep_per_decade"] = base.creep_per_decade;
  truth["amplifier_offset_v"] = base.amplifier_offset_v;
  truth["rail_v"] = base.rail_v;
  truth["tester_noise_n"] = base.tester_noise_n;
  truth["adc_noise_counts"] = base.adc_noise_counts;
  truth["conditioning_cycles"] = base.conditioning_cycles;
  truth["pair_sensor"] = "index_tip";
  truth["pair_offset_s"] = offset;
  nlohmann::ordered_json curve = nlohmann::ordered_json::array();
  for (int code = 0; code <= 4000; code += 250)
    curve.push_back({{"adc", code}, {"force_n", generator_truth_force_n(base, code)}});
  truth["truth_curve"] = curve;
  put("truth.json", truth.dump(2) + "\n");
  return files;
}

}  // namespace foldhand::calibrate
