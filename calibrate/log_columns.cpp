// Lab logs, the columns: which column is time, force and each sensor's ADC, and their values in
// SI (select_columns, sensor_column; the table itself is log_reader.cpp's).
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "calibrate/log_reader.hpp"
#include "model/io/ascii_text.hpp"
#include "model/io/input_error.hpp"

namespace foldhand::calibrate {
namespace {

bool contains(const std::string& hay, const char* needle) {
  return hay.find(needle) != std::string::npos;
}

int find_named(const Table& t, const std::string& want, const std::string& role) {
  const std::string w = io::ascii_lower(io::ascii_trim(want));
  for (size_t c = 0; c < t.columns.size(); ++c)
    if (io::ascii_lower(t.columns[c].name) == w || io::ascii_lower(t.columns[c].header) == w)
      return static_cast<int>(c);
  std::string have;
  for (const auto& c : t.columns) have += (have.empty() ? "" : ", ") + ("'" + c.header + "'");
  throw InputError(t.source, t.header_line, want,
                   "no " + role + " column of that name (columns: " + have + ")");
}

std::string list_names(const Table& t, const std::vector<int>& idx) {
  std::string s;
  for (int i : idx) s += (s.empty() ? "" : ", ") + ("'" + t.columns[i].header + "'");
  return s;
}

// The time column: the one named by the choice, or the only one whose unit is a time or whose
// name says time.
int time_column(const Table& t, const ColumnChoice& choice) {
  if (!choice.time.empty()) return find_named(t, choice.time, "time");
  std::vector<int> cand;
  for (int c = 0; c < static_cast<int>(t.columns.size()); ++c) {
    const std::string n = io::ascii_lower(t.columns[c].name),
                      u = io::ascii_lower(t.columns[c].unit);
    if (u == "s" || u == "ms" || u == "min" || u == "sec" || contains(n, "time") ||
        contains(n, "zeit") || n == "t")
      cand.push_back(c);
  }
  if (cand.size() > 1)
    throw InputError(t.source, t.header_line, "time",
                     "ambiguous time column (" + list_names(t, cand) + "): choose with --time-col");
  return cand.size() == 1 ? cand[0] : -1;
}

// The force column: named by the choice, or the only other one with a force unit or name.
int force_column(const Table& t, const ColumnChoice& choice, int time_col) {
  if (!choice.force.empty()) return find_named(t, choice.force, "force");
  std::vector<int> cand;
  for (int c = 0; c < static_cast<int>(t.columns.size()); ++c) {
    const std::string n = io::ascii_lower(t.columns[c].name);
    if (c != time_col && (is_force_unit(t.columns[c].unit) || contains(n, "force") ||
                          contains(n, "load") || contains(n, "kraft")))
      cand.push_back(c);
  }
  if (cand.size() > 1)
    throw InputError(
        t.source, t.header_line, "force",
        "ambiguous force column (" + list_names(t, cand) + "): choose with --force-col");
  return cand.size() == 1 ? cand[0] : -1;
}

// The ADC columns: those named by the choice, or every other column whose name or unit says
// counts, or that is named after a sensor of the hand.
std::vector<int> adc_columns(const Table& t, const ColumnChoice& choice, int time_col,
                             int force_col, const std::vector<std::string>& sensor_names) {
  std::vector<int> adc_cols;
  if (!choice.adc.empty()) {
    for (const auto& a : choice.adc) adc_cols.push_back(find_named(t, a, "ADC"));
    return adc_cols;
  }
  for (int c = 0; c < static_cast<int>(t.columns.size()); ++c) {
    if (c == time_col || c == force_col) continue;
    const std::string n = io::ascii_lower(t.columns[c].name),
                      u = io::ascii_lower(t.columns[c].unit);
    bool adc = contains(n, "adc") || contains(n, "raw") || contains(n, "count") ||
               contains(n, "code") || u == "counts" || u == "count" || u == "lsb";
    for (const auto& s : sensor_names)
      if (io::ascii_lower(s) == n) adc = true;
    if (adc) adc_cols.push_back(c);
  }
  return adc_cols;
}

// Time in seconds, strictly increasing.
void read_time(const Table& t, int time_col, LogStream& out) {
  const TableColumn& col = t.columns[time_col];
  double k;
  try {
    k = time_unit_to_s(col.unit);
  } catch (const std::invalid_argument& e) {
    throw InputError(t.source, t.header_line, col.name, e.what());
  }
  const size_t rows = t.lines.size();
  out.has_time = true;
  out.time_s.resize(rows);
  for (size_t r = 0; r < rows; ++r) {
    out.time_s[r] = t.values[time_col][r] * k;
    // A finite value can overflow in the unit conversion (1e307 min).
    if (!std::isfinite(out.time_s[r]))
      throw InputError(t.source, t.lines[r], col.name,
                       "time out of range in seconds (expected a finite number)");
    if (r > 0 && !(out.time_s[r] > out.time_s[r - 1]))
      throw InputError(t.source, t.lines[r], col.name,
                       "time must increase strictly (previous row has " +
                           std::to_string(t.values[time_col][r - 1]) + ")");
  }
}

// Force in newtons; the column must say its unit.
void read_force(const Table& t, int force_col, LogStream& out) {
  const TableColumn& col = t.columns[force_col];
  if (col.unit.empty())
    throw InputError(t.source, t.header_line, col.name,
                     "force column has no unit: give it in the header ('Force (N)', "
                     "'force_n', 'Load_kN') or in a units row");
  double k;
  try {
    k = force_unit_to_n(col.unit);
  } catch (const std::invalid_argument& e) {
    throw InputError(t.source, t.header_line, col.name, e.what());
  }
  const size_t rows = t.lines.size();
  out.has_force = true;
  out.force_n.resize(rows);
  for (size_t r = 0; r < rows; ++r) {
    out.force_n[r] = t.values[force_col][r] * k;
    if (!std::isfinite(out.force_n[r]))  // 1e306 kN
      throw InputError(t.source, t.lines[r], col.name,
                       "force out of range in N (expected a finite number)");
  }
}

// ADC codes, each within 0 … the full-scale code.
void read_adc(const Table& t, int c, int adc_full_code, LogStream& out) {
  const TableColumn& col = t.columns[c];
  for (size_t r = 0; r < t.lines.size(); ++r) {
    const double v = t.values[c][r];
    if (v < 0 || v > adc_full_code)
      throw InputError(
          t.source, t.lines[r], col.name,
          "ADC value " + std::to_string(v) + " outside 0…" + std::to_string(adc_full_code));
  }
  out.adc_names.push_back(col.name);
  out.adc.push_back(t.values[c]);
}

}  // namespace

LogStream select_columns(const Table& t, const ColumnChoice& choice, bool need_time,
                         bool need_force, bool need_adc, int adc_full_code,
                         const std::vector<std::string>& sensor_names) {
  const int time_col = time_column(t, choice);
  const int force_col = force_column(t, choice, time_col);
  const std::vector<int> adc_cols = adc_columns(t, choice, time_col, force_col, sensor_names);
  LogStream out;
  out.source = t.source;
  out.lines = t.lines;
  if (need_time && time_col < 0)
    throw InputError(t.source, t.header_line, "time",
                     "no time column found (expected a unit s/ms/min or a name containing 'time'; "
                     "choose with --time-col)");
  if (need_force && force_col < 0)
    throw InputError(t.source, t.header_line, "force",
                     "no force column found (expected a force unit N/kN/gf/kgf/lbf/lbs or a name "
                     "containing 'force' or 'load'; choose with --force-col)");
  if (need_adc && adc_cols.empty())
    throw InputError(t.source, t.header_line, "adc",
                     "no ADC column found (expected a name containing 'adc', 'raw', 'counts' or a "
                     "sensor name; choose with --adc-col)");
  if (time_col >= 0) read_time(t, time_col, out);
  if (force_col >= 0) read_force(t, force_col, out);
  for (int c : adc_cols) read_adc(t, c, adc_full_code, out);
  return out;
}

int sensor_column(const LogStream& ls, const std::string& sensor, int header_line,
                  const std::vector<std::string>& hand_sensors) {
  const int n = static_cast<int>(ls.adc_names.size());
  std::string have;
  for (const auto& a : ls.adc_names) have += (have.empty() ? "'" : ", '") + a + "'";
  if (n == 0) throw InputError(ls.source, header_line, "adc", "no ADC column");
  if (sensor.empty()) {
    if (n == 1) return 0;
    throw InputError(ls.source, header_line, "adc",
                     "several ADC columns (" + have +
                         "): choose the sensor with --sensor, --log SENSOR=FILE or --adc-col");
  }
  const std::string want = io::ascii_lower(sensor);
  if (n == 1) {
    // The one column is this sensor's whatever it is called, but a column named after another
    // sensor of the hand is most likely the wrong log.
    const std::string col = io::ascii_lower(ls.adc_names[0]);
    if (col != want)
      for (const auto& h : hand_sensors)
        if (io::ascii_lower(h) == col && col != want)
          throw InputError(ls.source, header_line, sensor,
                           "the only ADC column, '" + ls.adc_names[0] +
                               "', is another sensor of the hand: is this the right log?");
    return 0;
  }
  for (int c = 0; c < n; ++c)
    if (io::ascii_lower(ls.adc_names[c]) == want) return c;
  std::vector<int> cand;
  for (int c = 0; c < n; ++c)
    if (io::ascii_lower(ls.adc_names[c]).find(want) != std::string::npos) cand.push_back(c);
  if (cand.size() == 1) return cand[0];
  if (cand.empty())
    throw InputError(ls.source, header_line, sensor,
                     "no ADC column of that name, nor one containing it (columns: " + have + ")");
  std::string amb;
  for (int c : cand) amb += (amb.empty() ? "'" : ", '") + ls.adc_names[c] + "'";
  throw InputError(
      ls.source, header_line, sensor,
      "ambiguous: several ADC columns contain the name (" + amb + "): choose with --adc-col");
}

}  // namespace foldhand::calibrate
