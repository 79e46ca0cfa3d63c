#include "calibrate/pipeline.hpp"

#include <cmath>
#include <map>

#include "model/io/atomic_file.hpp"
#include "model/io/input_error.hpp"
#include "model/io/sha256.hpp"
#include "model/io/version.hpp"

namespace foldhand::calibrate {

model::SensorFrontEnd front_end_for(const model::Hand& hand, const std::string& sensor) {
  const int i = hand.sensor_index(sensor);
  if (i >= 0) return hand.sensors[i].front_end;
  if (hand.sensors.empty())
    throw InputError("", 0, "sensors",
                     "the hand has no sensors: no front end for '" + sensor + "'");
  const auto& fe = hand.sensors.front().front_end;
  for (const auto& s : hand.sensors) {
    const auto& o = s.front_end;
    if (o.v_ref_v != fe.v_ref_v || o.feedback_resistance_ohm != fe.feedback_resistance_ohm ||
        o.adc_bits != fe.adc_bits || o.adc_reference_v != fe.adc_reference_v)
      throw InputError("", 0, sensor,
                       "not a sensor of the hand, and the hand's sensors differ in front end: name "
                       "the sensor with --sensor");
  }
  return fe;
}

namespace {

std::vector<std::string> sensor_names(const model::Hand& h) {
  std::vector<std::string> v;
  for (const auto& s : h.sensors) v.push_back(s.name);
  return v;
}

int common_full_code(const model::Hand& h) {
  int bits = h.sensors.empty() ? 12 : h.sensors.front().front_end.adc_bits;
  for (const auto& s : h.sensors) bits = std::max(bits, s.front_end.adc_bits);
  return (1 << bits) - 1;
}

void append(SensorSeries& s, const std::string& source, const std::vector<double>& t,
            const std::vector<double>& f, const std::vector<double>& a) {
  if (std::find(s.sources.begin(), s.sources.end(), source) == s.sources.end())
    s.sources.push_back(source);
  // Successive files of one sensor are placed one after the other in time so that cycle
  // detection sees separate records.
  const double shift = s.time_s.empty() ? 0.0 : s.time_s.back() + 1.0 - (t.empty() ? 0 : t.front());
  for (size_t i = 0; i < f.size(); ++i) {
    s.time_s.push_back(t[i] + shift);
    s.force_n.push_back(f[i]);
    s.adc.push_back(a[i]);
  }
}

}  // namespace

CalibrationRun run_calibration(const FitRequest& req, const model::Hand& hand) {
  CalibrationRun run;
  CalibrationSet& set = run.set;
  set.tool_version = kVersion;
  set.options = req.options_text;
  set.seed = req.fit.seed;
  set.cv_folds = req.fit.cv_folds;
  set.loss = loss_name(req.fit.loss);
  set.loss_scale_n = req.fit.loss_scale_n;
  const std::vector<std::string> names = sensor_names(hand);
  const int full = common_full_code(hand);
  std::map<std::string, size_t> by_name;
  auto series_for = [&](const std::string& name) -> SensorSeries& {
    auto it = by_name.find(name);
    if (it != by_name.end()) return run.series[it->second];
    by_name[name] = run.series.size();
    run.series.push_back({});
    run.series.back().sensor = name;
    return run.series.back();
  };
  auto record_input = [&](const std::string& path, const std::string& text) {
    set.input_files.push_back(path);
    set.input_sha256.push_back(io::sha256_hex(text));
  };

  const bool two_stream = !req.tester_log.empty() || !req.controller_log.empty();
  if (two_stream && (req.tester_log.empty() || req.controller_log.empty()))
    throw InputError("", 0, req.tester_log.empty() ? "--tester-log" : "--controller-log",
                     "two-stream logs need both --tester-log and --controller-log");
  if (!two_stream && req.logs.empty())
    throw InputError("", 0, "LOG", "no input: give LOG files or --tester-log/--controller-log");

  for (const auto& path : req.logs) {
    const std::string text = io::read_file(path);
    record_input(path, text);
    const Table t = parse_table(text, path);
    ColumnChoice ch = req.columns;
    LogStream ls = select_columns(t, ch, false, true, true, full, names);
    if (!ls.has_time) {  // row index as time: only the order matters for segmentation
      ls.time_s.resize(ls.force_n.size());
      for (size_t i = 0; i < ls.time_s.size(); ++i) ls.time_s[i] = static_cast<double>(i);
    }
    if (ls.adc.size() > 1 && req.sensor.empty())
      throw InputError(path, t.header_line, "adc",
                       "several ADC columns: choose one with --sensor or --adc-col");
    for (size_t c = 0; c < ls.adc.size(); ++c) {
      if (ls.adc.size() > 1 && ls.adc_names[c] != req.sensor) continue;
      const std::string name = req.sensor.empty() ? ls.adc_names[c] : req.sensor;
      append(series_for(name), path, ls.time_s, ls.force_n, ls.adc[c]);
    }
    if (ls.adc.size() > 1 && by_name.find(req.sensor) == by_name.end())
      throw InputError(path, t.header_line, req.sensor, "no ADC column of that name");
  }

  if (two_stream) {
    const std::string ttext = io::read_file(req.tester_log);
    const std::string ctext = io::read_file(req.controller_log);
    record_input(req.tester_log, ttext);
    record_input(req.controller_log, ctext);
    const Table tt = parse_table(ttext, req.tester_log);
    const Table ct = parse_table(ctext, req.controller_log);
    ColumnChoice tch = req.columns, cch = req.columns;
    tch.adc.clear();
    cch.force.clear();
    const LogStream tester = select_columns(tt, tch, true, true, false, full, {});
    const LogStream ctrl = select_columns(ct, cch, true, false, true, full, names);
    int col = -1;
    if (!req.sensor.empty()) {
      for (size_t c = 0; c < ctrl.adc_names.size(); ++c)
        if (ctrl.adc_names[c] == req.sensor) col = static_cast<int>(c);
      if (col < 0)
        throw InputError(req.controller_log, ct.header_line, req.sensor,
                         "no ADC column of that name in the controller log");
    } else if (ctrl.adc.size() == 1) {
      col = 0;
    } else {
      throw InputError(req.controller_log, ct.header_line, "adc",
                       "several ADC columns: choose the sensor under test with --sensor");
    }
    Alignment al;
    try {
      al =
          estimate_offset(tester.time_s, tester.force_n, ctrl.time_s, ctrl.adc[col], req.alignment);
    } catch (const std::invalid_argument& e) {
      throw InputError(req.controller_log, 0, "time", std::string("cannot align: ") + e.what());
    }
    run.alignment = al;
    set.has_time_offset = true;
    set.time_offset_s = al.offset_s;
    set.time_offset_sigma_s = al.sigma_s;
    // Resample the tester force at the controller's sample times (tester clock).
    std::vector<double> tq(ctrl.time_s.size());
    for (size_t i = 0; i < tq.size(); ++i) tq[i] = ctrl.time_s[i] - al.offset_s;
    const std::vector<double> f = interpolate(tester.time_s, tester.force_n, tq);
    std::vector<double> t2, f2, a2;
    for (size_t i = 0; i < tq.size(); ++i)
      if (std::isfinite(f[i])) {
        t2.push_back(tq[i]);
        f2.push_back(f[i]);
        a2.push_back(ctrl.adc[col][i]);
      }
    append(series_for(ctrl.adc_names[col]), req.controller_log, t2, f2, a2);
  }

  for (auto& s : run.series) {
    const model::SensorFrontEnd fe = front_end_for(hand, s.sensor);
    preprocess(s, fe.adc_bits, req.preprocess);
    if (req.progress)
      req.progress("sensor " + s.sensor + ": " + std::to_string(s.size()) + " samples, " +
                   std::to_string(s.cycles) + " cycles; fitting");
    SensorFit fit = fit_sensor(s, fe, req.fit);
    // One method for the run when all sensors agree; otherwise say so (each sensor's report
    // section names its own).
    if (set.sensors.empty())
      set.cv_fold_method = fit.fold_method;
    else if (set.cv_fold_method != fit.fold_method)
      set.cv_fold_method = "mixed";
    set.sensors.push_back(fit.calibration);
    run.fits.push_back(std::move(fit));
  }
  return run;
}

}  // namespace foldhand::calibrate
