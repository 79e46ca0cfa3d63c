// `foldhand calibrate fit|eval|generate` (merge and check: cli/calibrate_merge.cpp,
// cli/calibrate_check.cpp): FlexiForce calibration from tensile-test logs
// (calibrate/README.md).
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "calibrate/calibration.hpp"
#include "calibrate/generator.hpp"
#include "calibrate/pipeline.hpp"
#include "calibrate/report.hpp"
#include "cli/command.hpp"
#include "cli/flag_errors.hpp"
#include "model/hand/default_hand.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/io/input_error.hpp"
#include "model/io/output_lock.hpp"

namespace {

using namespace foldhand;
using namespace foldhand::calibrate;

struct FitCli {
  std::vector<std::string> logs;
  std::vector<std::string> sensor_logs, pairs;  // SENSOR=FILE, SENSOR=TESTER,CONTROLLER
  std::string date;
  bool skip_bad_lines = false;
  std::string tester, controller, sensor, model = "auto", loss = "none", folds_by = "auto";
  std::string time_col, force_col;
  std::vector<std::string> adc_cols;
  double loss_scale_n = 0, max_offset_s = 0, turn_fraction = 0.05;
  int cv_folds = 5, skip_cycles = 0, saturation_code = -1;
  unsigned long long seed = 1;
  std::string hand_file, out, report;
  bool json = false;
};

// The options as one deterministic line (recorded in the calibration JSON).
std::string options_text(const FitCli& o) {
  std::ostringstream s;
  s << "--model " << o.model << " --loss " << o.loss << " --loss-scale-n " << o.loss_scale_n
    << " --cv-folds " << o.cv_folds << " --cv-folds-by " << o.folds_by << " --seed " << o.seed
    << " --skip-cycles " << o.skip_cycles << " --saturation-code " << o.saturation_code
    << " --turn-fraction " << o.turn_fraction << " --max-offset-s " << o.max_offset_s;
  if (!o.sensor.empty()) s << " --sensor " << o.sensor;
  if (!o.date.empty()) s << " --date " << o.date;
  if (o.skip_bad_lines) s << " --skip-bad-lines";
  if (!o.time_col.empty()) s << " --time-col '" << o.time_col << "'";
  if (!o.force_col.empty()) s << " --force-col '" << o.force_col << "'";
  for (const auto& a : o.adc_cols) s << " --adc-col '" << a << "'";
  s << " --hand " << (o.hand_file.empty() ? "<default>" : o.hand_file);
  return s.str();
}

// "SENSOR=REST" → {SENSOR, REST}; the sensor name is everything before the first '='.
std::pair<std::string, std::string> split_mapping(const std::string& arg, const char* option,
                                                  const char* expected) {
  const size_t eq = arg.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == arg.size())
    throw InputError("", 0, option, "expected " + std::string(expected) + ", got '" + arg + "'");
  return {arg.substr(0, eq), arg.substr(eq + 1)};
}

void run_fit(const FitCli& o) {
  FitRequest req;
  req.logs = o.logs;
  for (const auto& a : o.sensor_logs) {
    const auto [sensor, file] = split_mapping(a, "--log", "SENSOR=FILE");
    req.sensor_logs.push_back({sensor, file, "", ""});
  }
  for (const auto& a : o.pairs) {
    const auto [sensor, files] = split_mapping(a, "--pair", "SENSOR=TESTER,CONTROLLER");
    const size_t comma = files.find(',');
    if (comma == std::string::npos || comma == 0 || comma + 1 == files.size())
      throw InputError("", 0, "--pair", "expected SENSOR=TESTER,CONTROLLER, got '" + a + "'");
    req.sensor_logs.push_back({sensor, "", files.substr(0, comma), files.substr(comma + 1)});
  }
  req.date = o.date;
  req.skip_bad_lines = o.skip_bad_lines;
  req.tester_log = o.tester;
  req.controller_log = o.controller;
  req.sensor = o.sensor;
  req.columns.time = o.time_col;
  req.columns.force = o.force_col;
  req.columns.adc = o.adc_cols;
  req.preprocess.skip_cycles = o.skip_cycles;
  req.preprocess.saturation_code = o.saturation_code;
  req.preprocess.turn_fraction = o.turn_fraction;
  req.fit.model = o.model;
  try {
    if (o.model != "auto") model_from_name(o.model);
    req.fit.loss = loss_from_name(o.loss);
  } catch (const std::invalid_argument& e) {
    throw InputError("", 0, o.model != "auto" ? "--model" : "--loss", e.what());
  }
  if (o.cv_folds < 2) throw InputError("", 0, "--cv-folds", "expected at least 2 folds");
  req.fit.loss_scale_n = o.loss_scale_n;
  req.fit.cv_folds = o.cv_folds;
  req.fit.fold_method = o.folds_by;
  req.fit.seed = o.seed;
  req.alignment.seed = o.seed;
  req.alignment.max_offset_s = o.max_offset_s;
  req.options_text = options_text(o);
  req.progress = [](const std::string& m) { std::cerr << "  " << m << "\n"; };
  const model::Hand hand =
      o.hand_file.empty() ? model::default_hand() : model::load_hand_file(o.hand_file);
  if (!o.report.empty() && !gnuplot_available())
    throw std::runtime_error(
        "--report needs gnuplot (pngcairo terminal) on PATH; install it (Debian: apt install "
        "gnuplot) or omit --report");
  std::cerr << "foldhand calibrate: fitting";
  if (!o.tester.empty()) std::cerr << " " << o.tester << " + " << o.controller;
  for (const auto& l : o.logs) std::cerr << " " << l;
  for (const auto& l : o.sensor_logs) std::cerr << " " << l;
  for (const auto& l : o.pairs) std::cerr << " " << l;
  std::cerr << " (model " << o.model << ", loss " << o.loss << ")\n";
  if (o.logs.empty() && o.sensor_logs.empty() && o.pairs.empty() && o.tester.empty() &&
      o.controller.empty())
    throw InputError("", 0, "LOG",
                     "no input: give LOG files, --log SENSOR=FILE, --pair SENSOR=TESTER,CONTROLLER "
                     "or --tester-log/--controller-log");
  const CalibrationRun run = cli::with_flag_names({{"date", "--date"},
                                                   {"tester_log", "--tester-log"},
                                                   {"controller_log", "--controller-log"},
                                                   {"sensor_logs", "--log"},
                                                   {"logs", "LOG"}},
                                                  [&] { return run_calibration(req, hand); });
  const std::string text = calibration_to_json(run.set);
  cli::emit(text, o.out);
  for (const auto& s : run.set.sensors)
    std::cerr << "  " << s.sensor << ": " << s.model << ", RMSE " << s.metrics.rmse_n << " N ("
              << s.metrics.rmse_percent_fs << " % FS), CV RMSE " << s.metrics.cv_rmse_n << " N, "
              << s.metrics.samples_used << " samples, " << s.metrics.samples_saturated
              << " saturated\n";
  for (const auto& [sensor, a] : run.alignments)
    std::cerr << "  " << sensor << ": time offset " << a.offset_s << " s ± " << a.sigma_s << " s\n";
  if (!o.report.empty()) {
    const io::OutputLock lock(o.report, "--report");  // one writer; a killed one's leftovers go
    write_report(run, o.report);
    std::cerr << "  report: " << o.report << "/report.md\n";
  }
  if (o.json) cli::emit(text);
}

std::string cli_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

struct EvalCli {
  std::string file, sensor;
  std::vector<double> adc;
  bool json = false;
};

void run_eval(const EvalCli& o) {
  const CalibrationSet set = read_calibration_json(o.file);
  const SensorCalibration* s = nullptr;
  if (o.sensor.empty()) {
    if (set.sensors.size() != 1)
      throw InputError(o.file, 0, "--sensor",
                       "the file holds " + std::to_string(set.sensors.size()) +
                           " sensors: choose one with --sensor");
    s = &set.sensors.front();
  } else {
    s = set.find(o.sensor);
    if (!s) {
      std::string have;
      for (const auto& x : set.sensors) have += (have.empty() ? "" : ", ") + x.sensor;
      throw InputError(o.file, 0, "--sensor", "no sensor '" + o.sensor + "' (have: " + have + ")");
    }
  }
  nlohmann::ordered_json j;
  j["sensor"] = s->sensor;
  j["model"] = s->model;
  j["adc"] = o.adc;
  // A code the sensor's ADC cannot produce is an input error, not a number to extrapolate to.
  const double full = std::ldexp(1.0, s->adc_bits) - 1.0;
  for (double a : o.adc)
    if (!(a >= 0 && a <= full))
      throw InputError(o.file, 0, "--adc",
                       "ADC code " + cli_number(a) + " is outside 0…" + cli_number(full) +
                           " (sensor '" + s->sensor + "' is read by a " +
                           std::to_string(s->adc_bits) + "-bit ADC)");
  std::vector<double> f, b;
  std::vector<bool> in_range;
  for (double a : o.adc) {
    f.push_back(s->force_n(a));
    b.push_back(s->force_band_n(a));
    in_range.push_back(a >= s->adc_min && a <= s->adc_max && a < s->adc_saturation);
  }
  j["force_n"] = f;
  j["band95_n"] = b;
  j["in_range"] = in_range;
  if (o.json) {
    cli::emit(j.dump(2) + "\n");
    return;
  }
  std::ostringstream out;
  out << "# sensor " << s->sensor << " (" << s->model << "); valid ADC " << s->adc_min << "…"
      << s->adc_max << "\n# adc force_n band95_n\n";
  for (size_t i = 0; i < o.adc.size(); ++i) {
    out << o.adc[i] << " " << f[i] << " " << b[i] << (in_range[i] ? "" : "  # outside valid range")
        << "\n";
  }
  cli::emit(out.str());
}

foldhand::cli::Command reg("calibrate", 300, [](CLI::App& app) {
  auto* c = app.add_subcommand("calibrate", "FlexiForce calibration from tensile-test logs");
  c->require_subcommand(1);

  auto fo = std::make_shared<FitCli>();
  auto* fit = c->add_subcommand("fit", "Fit calibration curves (Ceres) to lab logs");
  fit->add_option("LOG", fo->logs, "Single-file logs (time, force, ADC)");
  fit->add_option("--log", fo->sensor_logs,
                  "SENSOR=FILE: a single-file log of that sensor (repeatable; the sensor's ADC "
                  "column is the only one, or the one named or uniquely containing SENSOR)");
  fit->add_option("--pair", fo->pairs,
                  "SENSOR=TESTER,CONTROLLER: a two-stream pair of that sensor (repeatable)");
  fit->add_option("--date", fo->date,
                  "Day the logs were taken, YYYY-MM-DD (recorded per sensor; checked by "
                  "calibrate check / firmware --max-age-days)");
  fit->add_flag("--skip-bad-lines", fo->skip_bad_lines,
                "Skip malformed lines (reported: count and first line numbers) instead of "
                "refusing the log");
  fit->add_option("--tester-log", fo->tester, "Two-stream: tester log (time, force)");
  fit->add_option("--controller-log", fo->controller,
                  "Two-stream: controller log (time, one ADC column per sensor)");
  fit->add_option("--sensor", fo->sensor,
                  "Sensor name (names a single ADC column; picks the column under test)");
  fit->add_option("--model", fo->model, "auto|linear|power|poly2|poly3|hysteresis")
      ->capture_default_str();
  fit->add_option("--loss", fo->loss, "none|huber|cauchy")->capture_default_str();
  fit->add_option("--loss-scale-n", fo->loss_scale_n,
                  "Robust loss scale in N (0: 1.345σ Huber / 2.385σ Cauchy, σ from the MAD)")
      ->capture_default_str();
  fit->add_option("--cv-folds", fo->cv_folds, "k of k-fold cross-validation")
      ->capture_default_str();
  fit->add_option("--cv-folds-by", fo->folds_by, "auto|cycle|shuffle")->capture_default_str();
  fit->add_option("--seed", fo->seed, "Seed (CV shuffle, bootstrap)")->capture_default_str();
  fit->add_option("--skip-cycles", fo->skip_cycles, "Exclude the first N (conditioning) cycles")
      ->capture_default_str();
  fit->add_option("--saturation-code", fo->saturation_code,
                  "Codes ≥ this are saturated (default: full scale or a detected rail)");
  fit->add_option("--turn-fraction", fo->turn_fraction,
                  "Turning-point threshold for loading/unloading, fraction of the force range")
      ->capture_default_str();
  fit->add_option("--max-offset-s", fo->max_offset_s,
                  "Two-stream: largest clock offset searched (0: any with ≥ 50 % overlap)");
  fit->add_option("--time-col", fo->time_col, "Time column name (default: auto)");
  fit->add_option("--force-col", fo->force_col, "Force column name (default: auto)");
  fit->add_option("--adc-col", fo->adc_cols, "ADC column name(s) (default: auto)");
  fit->add_option("--hand", fo->hand_file, "Hand file (YAML) with the sensors' front end");
  fit->add_option("--out", fo->out, "Calibration JSON to write (atomically)")->required();
  fit->add_option("--report", fo->report, "Directory for report.md and per-sensor PNG plots");
  fit->add_flag("--json", fo->json, "Also print the calibration JSON on stdout");
  fit->callback([fo] { run_fit(*fo); });

  auto eo = std::make_shared<EvalCli>();
  auto* ev = c->add_subcommand("eval", "Force in N for ADC codes from a calibration JSON");
  ev->add_option("CALIB", eo->file, "Calibration JSON")->required();
  ev->add_option("--sensor", eo->sensor, "Sensor name");
  ev->add_option("--adc", eo->adc, "ADC code(s)")->required();
  ev->add_flag("--json", eo->json, "JSON output (force_n list)");
  ev->callback([eo] { run_eval(*eo); });

  auto dir = std::make_shared<std::string>();
  auto seed = std::make_shared<unsigned long long>(1);
  auto rate = std::make_shared<double>(10);
  auto* gen = c->add_subcommand("generate", "Write synthetic example logs (documented generator)");
  gen->add_option("--out", *dir, "Directory to write into")->required();
  gen->add_option("--seed", *seed, "Seed")->capture_default_str();
  gen->add_option("--rate-hz", *rate, "Sample rate")->capture_default_str();
  gen->callback([dir, seed, rate] {
    for (const auto& f : write_example_logs(*dir, *seed, *rate)) std::cerr << "wrote " << f << "\n";
  });
});

}  // namespace
