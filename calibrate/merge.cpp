#include "calibrate/merge.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "calibrate/dates.hpp"
#include "model/io/input_error.hpp"
#include "model/io/version.hpp"

namespace foldhand::calibrate {

namespace {

struct Copy {
  size_t input;
  const SensorCalibration* cal;
};

// Two copies are the same calibration when their canonical JSON is the same.
std::string canonical(const SensorCalibration& s) {
  CalibrationSet one;
  one.has_fit = false;
  one.sensors.push_back(s);
  return calibration_to_json(one);
}

bool same_front_end(const SensorCalibration& a, const SensorCalibration& b) {
  auto eq = [](double x, double y) { return std::abs(x - y) <= 1e-9 * std::abs(y); };
  return a.adc_bits == b.adc_bits && eq(a.v_ref_v, b.v_ref_v) &&
         eq(a.feedback_resistance_ohm, b.feedback_resistance_ohm) &&
         eq(a.adc_reference_v, b.adc_reference_v);
}

bool same_front_end(const SensorCalibration& a, const model::SensorFrontEnd& fe) {
  auto eq = [](double x, double y) { return std::abs(x - y) <= 1e-9 * std::abs(y); };
  return a.adc_bits == fe.adc_bits && eq(a.v_ref_v, fe.v_ref_v) &&
         eq(a.feedback_resistance_ohm, fe.feedback_resistance_ohm) &&
         eq(a.adc_reference_v, fe.adc_reference_v);
}

std::string fe_text(const SensorCalibration& s) {
  char b[160];
  std::snprintf(b, sizeof b, "V_ref %g V, R_F %g ohm, %d-bit ADC at %g V", s.v_ref_v,
                s.feedback_resistance_ohm, s.adc_bits, s.adc_reference_v);
  return b;
}

std::string dated(const SensorCalibration& s) {
  return s.date.empty() ? "undated" : "dated " + s.date;
}

}  // namespace

MergeResult merge_calibrations(const std::vector<MergeInput>& inputs, const MergeOptions& opt) {
  if (inputs.empty()) throw InputError("", 0, "inputs", "no calibration files to merge");
  for (const auto& p : opt.prefer) {
    bool found = false;
    for (const auto& in : inputs) found = found || in.source == p;
    if (!found)
      throw InputError("", 0, "prefer",
                       "'" + p + "' is not one of the files being merged (give it as listed)");
  }
  // Sensors in order of first appearance, with every copy.
  std::vector<std::string> order;
  std::map<std::string, std::vector<Copy>> copies;
  for (size_t i = 0; i < inputs.size(); ++i)
    for (const auto& s : inputs[i].set.sensors) {
      if (!copies.count(s.sensor)) order.push_back(s.sensor);
      copies[s.sensor].push_back({i, &s});
    }

  MergeResult res;
  std::map<std::string, Copy> chosen;
  for (const auto& name : order) {
    const auto& cs = copies[name];
    Copy win = cs.front();
    bool all_same = true;
    for (const auto& c : cs) all_same = all_same && canonical(*c.cal) == canonical(*win.cal);
    if (cs.size() > 1 && !all_same) {
      std::string where;
      for (const auto& c : cs)
        where += (where.empty() ? "" : ", ") + inputs[c.input].source + " (" + dated(*c.cal) + ")";
      bool decided = false;
      if (opt.prefer_newest) {
        long best = -1;
        int n_best = 0;
        for (const auto& c : cs) {
          const auto d = parse_date_days(c.cal->date);
          if (!d)
            throw InputError(inputs[c.input].source, 0, "sensors[" + name + "].provenance.date",
                             "preferring the newest copy needs every copy of '" + name +
                                 "' dated; this one is undated (copies: " + where + ")");
          if (*d > best) {
            best = *d;
            n_best = 0;
            win = c;
          }
          if (*d == best) ++n_best;
        }
        if (n_best > 1)
          throw InputError("", 0, name,
                           "preferring the newest copy: several different copies of '" + name +
                               "' share the latest date (" + where + "); name the file to prefer");
        decided = true;
      }
      for (const auto& p : opt.prefer) {
        if (decided) break;
        for (const auto& c : cs)
          if (inputs[c.input].source == p) {
            win = c;
            decided = true;
            break;
          }
      }
      if (!decided)
        throw InputError("", 0, name,
                         "sensor '" + name + "' is calibrated in several files (" + where +
                             "); say which copy wins: a file to prefer, or the newest");
      res.notes.push_back("'" + name + "' taken from " + inputs[win.input].source + " (" +
                          dated(*win.cal) + "; copies in " + where + ")");
    }
    chosen.emplace(name, win);
  }

  // Front ends.
  if (opt.hand) {
    for (const auto& name : order) {
      const Copy& c = chosen.at(name);
      const int i = opt.hand->sensor_index(name);
      if (i < 0) {
        res.notes.push_back("'" + name + "' is not a sensor of the hand " + opt.hand_source +
                            "; kept, but foldhand firmware ignores it");
        continue;
      }
      if (!same_front_end(*c.cal, opt.hand->sensors[i].front_end))
        throw InputError(inputs[c.input].source, 0, "sensors[" + name + "].front_end",
                         "fitted for a front end (" + fe_text(*c.cal) +
                             ") other than the hand's sensors[" + std::to_string(i) +
                             "].front_end in " + opt.hand_source);
    }
  } else {
    const Copy& ref = chosen.at(order.front());
    for (const auto& name : order) {
      const Copy& c = chosen.at(name);
      if (!same_front_end(*c.cal, *ref.cal))
        throw InputError(inputs[c.input].source, 0, "sensors[" + name + "].front_end",
                         "'" + name + "' was fitted for another front end (" + fe_text(*c.cal) +
                             ") than '" + order.front() + "' in " + inputs[ref.input].source +
                             " (" + fe_text(*ref.cal) +
                             "); give --hand FILE to check each sensor against its own");
    }
  }

  CalibrationSet& out = res.set;
  out.tool_version = kVersion;
  out.options = opt.options_text;
  out.has_fit = false;
  for (const auto& in : inputs) {
    out.input_files.push_back(in.source);
    out.input_sha256.push_back(in.sha256);
  }
  std::vector<std::string> names = order;
  if (opt.hand) {
    // The hand's order first, then sensors it does not have, as they appeared.
    std::stable_sort(names.begin(), names.end(), [&](const std::string& a, const std::string& b) {
      const int ia = opt.hand->sensor_index(a), ib = opt.hand->sensor_index(b);
      return (ia < 0 ? 1 << 30 : ia) < (ib < 0 ? 1 << 30 : ib);
    });
  }
  for (const auto& n : names) out.sensors.push_back(*chosen.at(n).cal);
  return res;
}

}  // namespace foldhand::calibrate
