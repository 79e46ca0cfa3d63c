#include "calibrate/coverage.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "calibrate/dates.hpp"
#include "model/io/input_error.hpp"
#include "model/io/text_format.hpp"

namespace foldhand::calibrate {

const char* coverage_status_name(CoverageStatus s) {
  switch (s) {
    case CoverageStatus::kCovered:
      return "covered";
    case CoverageStatus::kMissing:
      return "missing";
    case CoverageStatus::kFrontEnd:
      return "front_end";
    case CoverageStatus::kStale:
      return "stale";
    case CoverageStatus::kUndated:
      return "undated";
  }
  return "?";
}

namespace {

std::string num(double v) {
  return io::fmt("%g", v);
}

std::string front_end_text(double v_ref, double r_f, int bits, double v_adc) {
  return "V_ref " + num(v_ref) + " V, R_F " + num(r_f) + " ohm, " + std::to_string(bits) +
         "-bit ADC at " + num(v_adc) + " V";
}

}  // namespace

CoverageReport check_coverage(const model::Hand& hand, const std::string& hand_source,
                              const CalibrationSet& set, const CoverageOptions& opt) {
  CoverageReport rep;
  for (size_t i = 0; i < hand.sensors.size(); ++i) {
    const model::Sensor& hs = hand.sensors[i];
    SensorCoverage c;
    c.sensor = hs.name;
    const SensorCalibration* cal = set.find(hs.name);
    if (!cal) {
      c.status = CoverageStatus::kMissing;
      c.key = "sensors";
      c.reason = "no calibration for sensor '" + hs.name + "' of the hand (sensors[" +
                 std::to_string(i) + "] in " + hand_source +
                 "); every sensor needs one: fit it (fit --log " + hs.name +
                 "=FILE) and merge it in (calibrate merge)";
      rep.sensors.push_back(c);
      continue;
    }
    c.date = cal->date;
    if (const auto d = parse_date_days(cal->date)) c.age_days = opt.today_days - *d;
    const auto& fe = hs.front_end;
    auto differs = [](double a, double b) { return std::abs(a - b) > 1e-9 * std::abs(b); };
    if (cal->adc_bits != fe.adc_bits) {
      c.status = CoverageStatus::kFrontEnd;
      c.key = "sensors[" + hs.name + "].adc.bits";
      c.reason = "calibrated for a " + std::to_string(cal->adc_bits) +
                 "-bit ADC but the hand's sensor is read with " + std::to_string(fe.adc_bits) +
                 " bits";
    } else if (differs(cal->v_ref_v, fe.v_ref_v) ||
               differs(cal->feedback_resistance_ohm, fe.feedback_resistance_ohm) ||
               differs(cal->adc_reference_v, fe.adc_reference_v)) {
      c.status = CoverageStatus::kFrontEnd;
      c.key = "sensors[" + hs.name + "].front_end";
      c.reason =
          "calibrated for a different front end (" +
          front_end_text(cal->v_ref_v, cal->feedback_resistance_ohm, cal->adc_bits,
                         cal->adc_reference_v) +
          ") than the hand's sensors[" + std::to_string(i) + "].front_end (" +
          front_end_text(fe.v_ref_v, fe.feedback_resistance_ohm, fe.adc_bits, fe.adc_reference_v) +
          "); v_ref_v, feedback_resistance_ohm, adc_reference_v must match";
    } else if (opt.max_age_days >= 0 && cal->date.empty()) {
      c.status = CoverageStatus::kUndated;
      c.key = "sensors[" + hs.name + "].provenance.date";
      c.reason = "undated calibration: its age cannot be checked against the " +
                 std::to_string(opt.max_age_days) + "-day limit (fit with --date YYYY-MM-DD)";
    } else if (opt.max_age_days >= 0 && c.age_days > opt.max_age_days) {
      c.status = CoverageStatus::kStale;
      c.key = "sensors[" + hs.name + "].provenance.date";
      c.reason = "stale: fitted on logs of " + cal->date + ", " + std::to_string(c.age_days) +
                 " days ago (limit " + std::to_string(opt.max_age_days) + " days)";
    }
    rep.sensors.push_back(c);
  }
  for (const auto& s : set.sensors)
    if (hand.sensor_index(s.sensor) < 0) rep.extra.push_back(s.sensor);
  return rep;
}

bool CoverageReport::accepted() const {
  for (const auto& s : sensors)
    if (s.status != CoverageStatus::kCovered) return false;
  return true;
}

std::string CoverageReport::refusal() const {
  std::string out;
  for (const auto& s : sensors)
    if (s.status != CoverageStatus::kCovered)
      out += (out.empty() ? "" : "\n  ") + ("'" + s.sensor + "': " + s.reason);
  return out;
}

void require_coverage(const CoverageReport& report, const std::string& calib_source) {
  if (report.accepted()) return;
  std::string key;
  int n = 0;
  for (const auto& s : report.sensors)
    if (s.status != CoverageStatus::kCovered) {
      if (key.empty()) key = s.key;
      ++n;
    }
  throw InputError(calib_source, 0, key,
                   (n == 1 ? "the calibration does not cover the hand: "
                           : std::to_string(n) + " sensors not usable:\n  ") +
                       report.refusal());
}

std::string CoverageReport::text(const std::string& calib_source) const {
  std::ostringstream s;
  s << "# calibration " << calib_source << ": "
    << (accepted() ? "covers every sensor of the hand" : "REFUSED by foldhand firmware") << "\n";
  s << "# sensor status date age_days reason\n";
  for (const auto& c : sensors)
    s << c.sensor << " " << coverage_status_name(c.status) << " " << (c.date.empty() ? "-" : c.date)
      << " " << (c.age_days >= 0 ? std::to_string(c.age_days) : "-")
      << (c.reason.empty() ? "" : "  # " + c.reason) << "\n";
  for (const auto& e : extra)
    s << e << " extra - -  # not a sensor of the hand; foldhand firmware ignores it\n";
  return s.str();
}

std::string CoverageReport::json() const {
  nlohmann::ordered_json j;
  j["accepted"] = accepted();
  nlohmann::ordered_json arr = nlohmann::ordered_json::array();
  for (const auto& c : sensors) {
    nlohmann::ordered_json o;
    o["sensor"] = c.sensor;
    o["status"] = coverage_status_name(c.status);
    if (!c.date.empty()) o["date"] = c.date;
    if (c.age_days >= 0) o["age_days"] = c.age_days;
    if (!c.reason.empty()) o["reason"] = c.reason;
    arr.push_back(o);
  }
  j["sensors"] = arr;
  j["extra"] = extra;
  return j.dump(2) + "\n";
}

}  // namespace foldhand::calibrate
