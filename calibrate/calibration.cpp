// Calibration value type: curve evaluation, 95 % band, and the calibration JSON (deterministic
// writer, strict reader).
#include "calibrate/calibration.hpp"

#include <boost/math/distributions/students_t.hpp>
#include <climits>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>

#include "calibrate/dates.hpp"
#include "calibrate/models.hpp"
#include "model/io/atomic_file.hpp"
#include "model/io/input_error.hpp"

namespace foldhand::calibrate {

namespace {

using Json = nlohmann::ordered_json;
constexpr const char* kSchemaV1 = "foldhand.calibration/1";

// Two-sided 95 % quantile: Student t with the fit's residual degrees of freedom (the covariance is
// scaled by the residual variance, so t is the right reference), the normal 1.96 when unknown.
double t95(int dof) {
  if (dof <= 0) return 1.959963984540054;
  boost::math::students_t dist(static_cast<double>(dof));
  return boost::math::quantile(boost::math::complement(dist, 0.025));
}

}  // namespace

double SensorCalibration::conductance_us(double adc) const {
  const double full = std::ldexp(1.0, adc_bits) - 1.0;
  return adc * adc_reference_v / (full * std::abs(v_ref_v) * feedback_resistance_ohm) * 1e6;
}

double SensorCalibration::force_branch_n(double adc, int branch) const {
  const ModelKind k = model_from_name(model);
  if (static_cast<int>(parameters.size()) != parameter_count(k))
    throw std::logic_error("calibration of '" + sensor + "': wrong parameter count for " + model);
  return model_force<double>(k, parameters.data(), conductance_us(adc), branch);
}

double SensorCalibration::force_n(double adc) const {
  return force_branch_n(adc, kMeanBranch);
}

double SensorCalibration::force_band_n(double adc) const {
  const ModelKind k = model_from_name(model);
  const int n = parameter_count(k);
  if (static_cast<int>(parameters.size()) != n || covariance.rows() != n || covariance.cols() != n)
    throw std::logic_error("calibration of '" + sensor + "': covariance does not match model");
  // Delta method: var F = ∇F ᵀ Σ ∇F, the gradient by forward-mode autodiff.
  using J = ceres::Jet<double, kMaxParameters>;
  J p[kMaxParameters];
  for (int i = 0; i < n; ++i) p[i] = J(parameters[i], i);
  const J f = model_force<J>(k, p, conductance_us(adc), kMeanBranch);
  Eigen::VectorXd g = f.v.head(n);
  const double var = std::max(0.0, g.dot(covariance * g));
  return t95(metrics.samples_used - n) * std::sqrt(var);
}

const SensorCalibration* CalibrationSet::find(const std::string& name) const {
  for (const auto& s : sensors)
    if (s.sensor == name) return &s;
  return nullptr;
}

// ---------------------------------------------------------------------------------------------
// Writer

namespace {

double finite_or_throw(double v, const std::string& what) {
  if (!std::isfinite(v)) throw std::runtime_error("calibration JSON: non-finite value in " + what);
  return v;
}

Json metrics_json(const FitMetrics& m, const std::string& where) {
  Json j;
  auto put = [&](const char* key, double v) { j[key] = finite_or_throw(v, where + "." + key); };
  put("rmse_n", m.rmse_n);
  put("mae_n", m.mae_n);
  put("max_error_n", m.max_error_n);
  put("rmse_percent_fs", m.rmse_percent_fs);
  put("max_error_percent_fs", m.max_error_percent_fs);
  put("r_squared", m.r_squared);
  put("hysteresis_percent_fs", m.hysteresis_percent_fs);
  put("repeatability_percent_fs", m.repeatability_percent_fs);
  put("cv_rmse_n", m.cv_rmse_n);
  put("aic", m.aic);
  put("bic", m.bic);
  j["samples_used"] = m.samples_used;
  j["samples_saturated"] = m.samples_saturated;
  return j;
}

}  // namespace

std::string calibration_to_json(const CalibrationSet& set) {
  Json root;
  root["schema"] = kCalibrationSchema;
  root["tool_version"] = set.tool_version;
  root["options"] = set.options;
  Json inputs = Json::array();
  for (size_t i = 0; i < set.input_files.size(); ++i) {
    Json in;
    in["file"] = set.input_files[i];
    in["sha256"] = i < set.input_sha256.size() ? set.input_sha256[i] : std::string();
    inputs.push_back(in);
  }
  root["inputs"] = inputs;
  if (set.has_fit) {
    Json fit;
    fit["seed"] = set.seed;
    fit["cv_folds"] = set.cv_folds;
    fit["cv_fold_method"] = set.cv_fold_method;
    fit["loss"] = set.loss;
    fit["loss_scale_n"] = finite_or_throw(set.loss_scale_n, "fit.loss_scale_n");
    if (set.has_time_offset) {
      fit["time_offset_s"] = finite_or_throw(set.time_offset_s, "fit.time_offset_s");
      fit["time_offset_sigma_s"] =
          finite_or_throw(set.time_offset_sigma_s, "fit.time_offset_sigma_s");
    }
    root["fit"] = fit;
  }
  Json sensors = Json::array();
  for (const auto& s : set.sensors) {
    const std::string where = "sensors[" + s.sensor + "]";
    Json j;
    j["sensor"] = s.sensor;
    j["model"] = s.model;
    j["parameter_names"] = s.parameter_names;
    Json params = Json::array();
    for (double v : s.parameters) params.push_back(finite_or_throw(v, where + ".parameters"));
    j["parameters"] = params;
    Json se = Json::array();
    for (double v : s.standard_errors) se.push_back(finite_or_throw(v, where + ".standard_errors"));
    j["standard_errors"] = se;
    Json cov = Json::array();
    for (Eigen::Index r = 0; r < s.covariance.rows(); ++r) {
      Json row = Json::array();
      for (Eigen::Index c = 0; c < s.covariance.cols(); ++c)
        row.push_back(finite_or_throw(s.covariance(r, c), where + ".covariance"));
      cov.push_back(row);
    }
    j["covariance"] = cov;
    Json adc;
    adc["min"] = s.adc_min;
    adc["max"] = s.adc_max;
    adc["saturation"] = s.adc_saturation;
    adc["bits"] = s.adc_bits;
    j["adc"] = adc;
    Json fe;
    fe["v_ref_v"] = s.v_ref_v;
    fe["feedback_resistance_ohm"] = s.feedback_resistance_ohm;
    fe["adc_reference_v"] = s.adc_reference_v;
    j["front_end"] = fe;
    j["full_scale_n"] = finite_or_throw(s.full_scale_n, where + ".full_scale_n");
    j["loss"] = s.loss;
    j["loss_scale_n"] = finite_or_throw(s.loss_scale_n, where + ".loss_scale_n");
    j["metrics"] = metrics_json(s.metrics, where + ".metrics");
    Json pv;
    if (!s.date.empty()) pv["date"] = s.date;
    pv["tool_version"] = s.fit_tool_version;
    pv["options"] = s.fit_options;
    Json pin = Json::array();
    for (size_t i = 0; i < s.input_files.size(); ++i)
      pin.push_back({{"file", s.input_files[i]},
                     {"sha256", i < s.input_sha256.size() ? s.input_sha256[i] : std::string()}});
    pv["inputs"] = pin;
    if (s.has_time_offset) {
      pv["time_offset_s"] = finite_or_throw(s.time_offset_s, where + ".provenance.time_offset_s");
      pv["time_offset_sigma_s"] =
          finite_or_throw(s.time_offset_sigma_s, where + ".provenance.time_offset_sigma_s");
    }
    j["provenance"] = pv;
    sensors.push_back(j);
  }
  root["sensors"] = sensors;
  return root.dump(2) + "\n";
}

// ---------------------------------------------------------------------------------------------
// Reader

namespace {

struct Reader {
  const std::string& source;

  [[noreturn]] void fail(const std::string& key, const std::string& msg) const {
    throw InputError(source, 0, key, msg);
  }
  const Json& member(const Json& obj, const std::string& path, const char* key) const {
    if (!obj.is_object()) fail(path, "expected an object");
    auto it = obj.find(key);
    if (it == obj.end()) fail(path.empty() ? key : path + "." + key, "missing required key");
    return *it;
  }
  static std::string join(const std::string& path, const char* key) {
    return path.empty() ? std::string(key) : path + "." + key;
  }
  std::string str(const Json& obj, const std::string& path, const char* key) const {
    const Json& v = member(obj, path, key);
    if (!v.is_string()) fail(join(path, key), "expected a string");
    return v.get<std::string>();
  }
  double num(const Json& obj, const std::string& path, const char* key) const {
    const Json& v = member(obj, path, key);
    if (!v.is_number()) fail(join(path, key), "expected a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(join(path, key), "expected a finite number");
    return d;
  }
  int integer(const Json& obj, const std::string& path, const char* key) const {
    const Json& v = member(obj, path, key);
    if (!v.is_number_integer()) fail(join(path, key), "expected an integer");
    // get<int> wraps a larger value silently (4294967308 would read as 12).
    const bool in_range = v.is_number_unsigned()
                              ? v.get<uint64_t>() <= uint64_t{INT_MAX}
                              : v.get<int64_t>() >= INT_MIN && v.get<int64_t>() <= INT_MAX;
    if (!in_range) fail(join(path, key), "expected an integer within ±2147483647");
    return v.get<int>();
  }
  std::vector<double> numbers(const Json& v, const std::string& path) const {
    if (!v.is_array()) fail(path, "expected an array of numbers");
    std::vector<double> out;
    for (size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_number()) fail(path + "[" + std::to_string(i) + "]", "expected a number");
      out.push_back(v[i].get<double>());
    }
    return out;
  }
};

int line_of_byte(const std::string& text, size_t byte) {
  byte = std::min(byte, text.size());
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + byte, '\n'));
}

// The text as JSON, its syntax errors on the line where they are.
Json parse_json_text(const std::string& text, const std::string& source) {
  Json root;
  try {
    root = Json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(source, line_of_byte(text, e.byte > 0 ? e.byte - 1 : 0), "",
                     std::string("not valid JSON: ") + e.what());
  } catch (const nlohmann::json::exception& e) {
    // A number too large for a double is out_of_range ("number overflow parsing '1e999'"), not a
    // parse_error, and carries no position: the line is where that text first occurs (found by
    // fuzz/fuzz_calibration_json).
    const std::string what = e.what();
    const size_t q = what.find('\'');
    const size_t q2 = q == std::string::npos ? q : what.find('\'', q + 1);
    const size_t at =
        q2 == std::string::npos ? std::string::npos : text.find(what.substr(q + 1, q2 - q - 1));
    throw InputError(source, at == std::string::npos ? 0 : line_of_byte(text, at), "number",
                     "not valid JSON: " + what);
  }
  return root;
}

// The optional "fit" block: the options of the run that wrote the file.
void read_fit_block(const Reader& r, const Json& root, CalibrationSet& set) {
  set.has_fit = root.contains("fit");
  if (root.contains("fit")) {
    const Json& fit = root["fit"];
    if (!fit.is_object()) r.fail("fit", "expected an object");
    const Json& seed = r.member(fit, "fit", "seed");
    if (!seed.is_number_unsigned() && !(seed.is_number_integer() && seed.get<long long>() >= 0))
      r.fail("fit.seed", "expected a non-negative integer");
    set.seed = seed.get<unsigned long long>();
    set.cv_folds = r.integer(fit, "fit", "cv_folds");
    set.cv_fold_method = r.str(fit, "fit", "cv_fold_method");
    set.loss = r.str(fit, "fit", "loss");
    set.loss_scale_n = r.num(fit, "fit", "loss_scale_n");
    if (fit.contains("time_offset_s")) {
      set.has_time_offset = true;
      set.time_offset_s = r.num(fit, "fit", "time_offset_s");
      set.time_offset_sigma_s = r.num(fit, "fit", "time_offset_sigma_s");
    }
  }
}

// A sensor's provenance: its own block (schema 2), or the file's (schema 1, which kept provenance
// per file only).
void read_provenance(const Reader& r, const Json& js, const std::string& path, bool v1,
                     const CalibrationSet& set, SensorCalibration& s) {
  if (v1) {
    // Schema 1 kept provenance per file only: every sensor was fitted by that run from (a
    // subset of) its inputs, on an unknown day.
    s.fit_tool_version = set.tool_version;
    s.fit_options = set.options;
    s.input_files = set.input_files;
    s.input_sha256 = set.input_sha256;
    s.has_time_offset = set.has_time_offset;
    s.time_offset_s = set.time_offset_s;
    s.time_offset_sigma_s = set.time_offset_sigma_s;
  } else {
    const std::string pp = path + ".provenance";
    const Json& pv = r.member(js, path, "provenance");
    if (!pv.is_object()) r.fail(pp, "expected an object");
    if (pv.contains("date")) {
      s.date = r.str(pv, pp, "date");
      if (!valid_date(s.date))
        r.fail(pp + ".date", "expected a date YYYY-MM-DD, got \"" + s.date + "\"");
    }
    s.fit_tool_version = r.str(pv, pp, "tool_version");
    s.fit_options = r.str(pv, pp, "options");
    const Json& pin = r.member(pv, pp, "inputs");
    if (!pin.is_array()) r.fail(pp + ".inputs", "expected an array");
    for (size_t k = 0; k < pin.size(); ++k) {
      const std::string ip = pp + ".inputs[" + std::to_string(k) + "]";
      s.input_files.push_back(r.str(pin[k], ip, "file"));
      const std::string h = r.str(pin[k], ip, "sha256");
      if (h.size() != 64 || h.find_first_not_of("0123456789abcdef") != std::string::npos)
        r.fail(ip + ".sha256", "expected 64 lower-case hex digits");
      s.input_sha256.push_back(h);
    }
    if (pv.contains("time_offset_s")) {
      s.has_time_offset = true;
      s.time_offset_s = r.num(pv, pp, "time_offset_s");
      s.time_offset_sigma_s = r.num(pv, pp, "time_offset_sigma_s");
    }
  }
}

// One entry of "sensors": model, parameters and covariance, ADC and front end, metrics.
SensorCalibration read_sensor(const Reader& r, const Json& js, const std::string& path, bool v1,
                              const CalibrationSet& set) {
  SensorCalibration s;
  s.sensor = r.str(js, path, "sensor");
  if (s.sensor.empty()) r.fail(path + ".sensor", "expected a non-empty name");
  if (set.find(s.sensor)) r.fail(path + ".sensor", "duplicate sensor '" + s.sensor + "'");
  s.model = r.str(js, path, "model");
  ModelKind kind;
  try {
    kind = model_from_name(s.model);
  } catch (const std::invalid_argument& e) {
    r.fail(path + ".model", e.what());
  }
  const int n = parameter_count(kind);
  const Json& names = r.member(js, path, "parameter_names");
  if (!names.is_array() || names.size() != static_cast<size_t>(n))
    r.fail(path + ".parameter_names",
           "expected " + std::to_string(n) + " names for model " + s.model);
  for (size_t k = 0; k < names.size(); ++k) {
    if (!names[k].is_string())
      r.fail(path + ".parameter_names[" + std::to_string(k) + "]", "expected a string");
    s.parameter_names.push_back(names[k].get<std::string>());
  }
  s.parameters = r.numbers(r.member(js, path, "parameters"), path + ".parameters");
  if (static_cast<int>(s.parameters.size()) != n)
    r.fail(path + ".parameters", "expected " + std::to_string(n) + " numbers for model " + s.model);
  if (js.contains("standard_errors"))
    s.standard_errors = r.numbers(js["standard_errors"], path + ".standard_errors");
  const Json& cov = r.member(js, path, "covariance");
  if (!cov.is_array() || cov.size() != static_cast<size_t>(n))
    r.fail(path + ".covariance",
           "expected a " + std::to_string(n) + "×" + std::to_string(n) + " matrix");
  s.covariance.resize(n, n);
  for (int a = 0; a < n; ++a) {
    const std::string rp = path + ".covariance[" + std::to_string(a) + "]";
    auto row = r.numbers(cov[a], rp);
    if (static_cast<int>(row.size()) != n) r.fail(rp, "expected " + std::to_string(n) + " numbers");
    for (int b = 0; b < n; ++b) s.covariance(a, b) = row[b];
  }
  const Json& adc = r.member(js, path, "adc");
  s.adc_min = r.integer(adc, path + ".adc", "min");
  s.adc_max = r.integer(adc, path + ".adc", "max");
  s.adc_saturation = r.integer(adc, path + ".adc", "saturation");
  s.adc_bits = r.integer(adc, path + ".adc", "bits");
  if (s.adc_bits < 1 || s.adc_bits > 24) r.fail(path + ".adc.bits", "expected 1…24");
  if (s.adc_min > s.adc_max) r.fail(path + ".adc", "expected min ≤ max");
  if (js.contains("front_end")) {
    const Json& fe = js["front_end"];
    s.v_ref_v = r.num(fe, path + ".front_end", "v_ref_v");
    s.feedback_resistance_ohm = r.num(fe, path + ".front_end", "feedback_resistance_ohm");
    s.adc_reference_v = r.num(fe, path + ".front_end", "adc_reference_v");
    if (s.v_ref_v == 0) r.fail(path + ".front_end.v_ref_v", "expected a non-zero voltage");
    if (s.feedback_resistance_ohm <= 0)
      r.fail(path + ".front_end.feedback_resistance_ohm", "expected a positive resistance");
    if (s.adc_reference_v <= 0)
      r.fail(path + ".front_end.adc_reference_v", "expected a positive voltage");
  }
  s.full_scale_n = r.num(js, path, "full_scale_n");
  if (js.contains("loss")) {
    s.loss = r.str(js, path, "loss");
    s.loss_scale_n = r.num(js, path, "loss_scale_n");
  }
  const Json& m = r.member(js, path, "metrics");
  const std::string mp = path + ".metrics";
  s.metrics.rmse_n = r.num(m, mp, "rmse_n");
  s.metrics.mae_n = r.num(m, mp, "mae_n");
  s.metrics.max_error_n = r.num(m, mp, "max_error_n");
  s.metrics.rmse_percent_fs = r.num(m, mp, "rmse_percent_fs");
  s.metrics.max_error_percent_fs = r.num(m, mp, "max_error_percent_fs");
  s.metrics.r_squared = r.num(m, mp, "r_squared");
  s.metrics.hysteresis_percent_fs = r.num(m, mp, "hysteresis_percent_fs");
  s.metrics.repeatability_percent_fs = r.num(m, mp, "repeatability_percent_fs");
  s.metrics.cv_rmse_n = r.num(m, mp, "cv_rmse_n");
  s.metrics.aic = r.num(m, mp, "aic");
  s.metrics.bic = r.num(m, mp, "bic");
  s.metrics.samples_used = r.integer(m, mp, "samples_used");
  s.metrics.samples_saturated = r.integer(m, mp, "samples_saturated");
  read_provenance(r, js, path, v1, set, s);
  return s;
}

}  // namespace

CalibrationSet parse_calibration_json(const std::string& text, const std::string& source) {
  const Json root = parse_json_text(text, source);
  Reader r{source};
  CalibrationSet set;
  if (!root.is_object()) r.fail("", "expected a JSON object at the top level");
  const std::string schema = r.str(root, "", "schema");
  if (schema != kCalibrationSchema && schema != kSchemaV1)
    r.fail("schema", "expected \"" + std::string(kCalibrationSchema) + "\" (or the older \"" +
                         kSchemaV1 + "\"), got \"" + schema +
                         "\"; a newer foldhand may have written it");
  const bool v1 = schema == kSchemaV1;
  set.tool_version = r.str(root, "", "tool_version");
  set.options = r.str(root, "", "options");
  const Json& inputs = r.member(root, "", "inputs");
  if (!inputs.is_array()) r.fail("inputs", "expected an array");
  for (size_t i = 0; i < inputs.size(); ++i) {
    const std::string path = "inputs[" + std::to_string(i) + "]";
    set.input_files.push_back(r.str(inputs[i], path, "file"));
    set.input_sha256.push_back(r.str(inputs[i], path, "sha256"));
    // Schema 1 hands these to every sensor's provenance, which schema 2 checks: check them here,
    // or the file would be read but not re-read once written as schema 2 (fuzz_calibration_json).
    const std::string& h = set.input_sha256.back();
    if (v1 && (h.size() != 64 || h.find_first_not_of("0123456789abcdef") != std::string::npos))
      r.fail(path + ".sha256", "expected 64 lower-case hex digits");
  }
  read_fit_block(r, root, set);
  const Json& sensors = r.member(root, "", "sensors");
  if (!sensors.is_array()) r.fail("sensors", "expected an array");
  for (size_t i = 0; i < sensors.size(); ++i) {
    const Json& js = sensors[i];
    const std::string path = "sensors[" + std::to_string(i) + "]";
    set.sensors.push_back(read_sensor(r, js, path, v1, set));
  }
  return set;
}

CalibrationSet read_calibration_json(const std::string& path) {
  return parse_calibration_json(io::read_file(path), path);
}

}  // namespace foldhand::calibrate
