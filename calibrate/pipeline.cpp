#include "calibrate/pipeline.hpp"

#include <cmath>
#include <map>

#include "calibrate/dates.hpp"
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

// The inputs of one run as they are read: the series per sensor (in order of first appearance),
// each file's SHA-256 for the provenance, and the clock alignments of two-stream pairs.
struct RunInputs {
  const FitRequest& req;
  std::vector<std::string> names;  // the hand's sensors
  int full = 0;                    // the hand's common ADC full-scale code
  CalibrationRun& run;
  std::map<std::string, size_t> by_name;
  std::map<std::string, std::string> sha_of;  // path → SHA-256 of its bytes
  std::map<std::string, int> pairs_of;        // sensor → two-stream pairs fitted
  std::map<std::string, Alignment> offset_of;

  SensorSeries& series_for(const std::string& name) {
    auto it = by_name.find(name);
    if (it != by_name.end()) return run.series[it->second];
    by_name[name] = run.series.size();
    run.series.push_back({});
    run.series.back().sensor = name;
    return run.series.back();
  }

  Table read_log(const std::string& path) {
    const std::string text = io::read_file(path);
    if (!sha_of.count(path)) {
      sha_of[path] = io::sha256_hex(text);
      run.set.input_files.push_back(path);
      run.set.input_sha256.push_back(sha_of[path]);
    }
    ParseOptions popt;
    popt.skip_bad_lines = req.skip_bad_lines;
    Table t = parse_table(text, path, popt);
    const std::string skipped = skipped_lines_summary(t);
    if (!skipped.empty() && req.progress) req.progress(path + ": " + skipped);
    return t;
  }

  // A single-file log: force and ADC columns side by side.
  void add_single_log(const SensorLog& job) {
    const std::string& path = job.log;
    const Table t = read_log(path);
    LogStream ls = select_columns(t, req.columns, false, true, true, full, names);
    if (!ls.has_time) {  // row index as time: only the order matters for segmentation
      ls.time_s.resize(ls.force_n.size());
      for (size_t i = 0; i < ls.time_s.size(); ++i) ls.time_s[i] = static_cast<double>(i);
    }
    if (job.sensor.empty() && !req.columns.adc.empty() && ls.adc.size() > 1) {
      // Several --adc-col columns without a sensor name: each column is its own sensor.
      for (size_t c = 0; c < ls.adc.size(); ++c)
        append(series_for(ls.adc_names[c]), path, ls.time_s, ls.force_n, ls.adc[c]);
      return;
    }
    const int c = sensor_column(ls, job.sensor, t.header_line, names);
    const std::string name = job.sensor.empty() ? ls.adc_names[c] : job.sensor;
    append(series_for(name), path, ls.time_s, ls.force_n, ls.adc[c]);
  }

  // A tester log (force) and a controller log (ADC) on two clocks: aligned, then the tester force
  // resampled at the controller's sample times (tester clock).
  void add_two_stream(const SensorLog& job) {
    const Table tt = read_log(job.tester_log);
    const Table ct = read_log(job.controller_log);
    ColumnChoice tch = req.columns, cch = req.columns;
    tch.adc.clear();
    cch.force.clear();
    const LogStream tester = select_columns(tt, tch, true, true, false, full, {});
    const LogStream ctrl = select_columns(ct, cch, true, false, true, full, names);
    const int col = sensor_column(ctrl, job.sensor, ct.header_line, names);
    const std::string name = job.sensor.empty() ? ctrl.adc_names[col] : job.sensor;
    Alignment al;
    try {
      al =
          estimate_offset(tester.time_s, tester.force_n, ctrl.time_s, ctrl.adc[col], req.alignment);
    } catch (const std::invalid_argument& e) {
      throw InputError(job.controller_log, 0, "time", std::string("cannot align: ") + e.what());
    }
    run.alignments.emplace_back(name, al);
    ++pairs_of[name];
    offset_of[name] = al;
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
    SensorSeries& ser = series_for(name);
    append(ser, job.controller_log, t2, f2, a2);
    append(ser, job.tester_log, {}, {}, {});
  }
};

// Every input as a (sensor, log | pair) job; the sensor "" means "as the column says".
std::vector<SensorLog> calibration_jobs(const FitRequest& req) {
  std::vector<SensorLog> jobs;
  for (const auto& path : req.logs) jobs.push_back({req.sensor, path, "", ""});
  const bool two_stream = !req.tester_log.empty() || !req.controller_log.empty();
  if (two_stream && (req.tester_log.empty() || req.controller_log.empty()))
    throw InputError("", 0, req.tester_log.empty() ? "tester_log" : "controller_log",
                     "two-stream logs need both a tester log and a controller log");
  if (two_stream) jobs.push_back({req.sensor, "", req.tester_log, req.controller_log});
  for (const auto& sl : req.sensor_logs) {
    if (sl.sensor.empty())
      throw InputError("", 0, "sensor_logs", "expected SENSOR=FILE with a non-empty sensor name");
    jobs.push_back(sl);
  }
  if (jobs.empty())
    throw InputError("", 0, "logs",
                     "no input: no single-file log, sensor log, two-stream pair or tester and "
                     "controller logs to fit");
  return jobs;
}

// One sensor's fit with its provenance: the files its samples came from, its clock offset when
// one pair gave it, the run's options.
SensorFit fit_with_provenance(RunInputs& in, SensorSeries& s, const model::Hand& hand) {
  const FitRequest& req = in.req;
  const model::SensorFrontEnd fe = front_end_for(hand, s.sensor);
  preprocess(s, fe.adc_bits, req.preprocess);
  if (req.progress)
    req.progress("sensor " + s.sensor + ": " + std::to_string(s.size()) + " samples, " +
                 std::to_string(s.cycles) + " cycles; fitting");
  FitOptions fo = req.fit;
  if (!fo.progress) fo.progress = req.progress;
  SensorFit fit = fit_sensor(s, fe, fo);
  SensorCalibration& c = fit.calibration;
  c.date = req.date;
  c.fit_tool_version = kVersion;
  c.fit_options = req.options_text;
  for (const auto& src : s.sources) {
    c.input_files.push_back(src);
    c.input_sha256.push_back(in.sha_of.at(src));
  }
  if (in.pairs_of.count(s.sensor) && in.pairs_of[s.sensor] == 1) {
    c.has_time_offset = true;
    c.time_offset_s = in.offset_of[s.sensor].offset_s;
    c.time_offset_sigma_s = in.offset_of[s.sensor].sigma_s;
  }
  if (hand.sensor_index(s.sensor) < 0 && req.progress)
    req.progress("note: '" + s.sensor +
                 "' is not a sensor of the hand; foldhand firmware will not use it");
  return fit;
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
  if (!req.date.empty() && !valid_date(req.date))
    throw InputError("", 0, "date",
                     "expected the day the logs were taken as YYYY-MM-DD, got '" + req.date + "'");
  RunInputs in{req, sensor_names(hand), common_full_code(hand), run, {}, {}, {}, {}};
  for (const SensorLog& job : calibration_jobs(req)) {
    if (!job.log.empty())
      in.add_single_log(job);
    else
      in.add_two_stream(job);
  }
  if (run.alignments.size() == 1) {
    set.has_time_offset = true;
    set.time_offset_s = run.alignments[0].second.offset_s;
    set.time_offset_sigma_s = run.alignments[0].second.sigma_s;
  }
  for (auto& s : run.series) {
    SensorFit fit = fit_with_provenance(in, s, hand);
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
