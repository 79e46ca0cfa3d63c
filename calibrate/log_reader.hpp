#pragma once
// Readers for tensile-tester and controller logs as labs produce them (see calibrate/README.md,
// "Log formats"): comma, semicolon or tab separated; one header row; units in the header
// (`Force (N)`, `Load [kgf]`) or in a units row under it (`"(kN)"`); quoted values; preamble and
// comment lines before the header; decimal commas when the separator is ';' or a tab.
//
// Every malformed input is refused with an InputError naming file:line and the column.
#include <string>
#include <vector>

namespace foldhand::calibrate {

struct TableColumn {
  std::string header;  // as written (quotes removed)
  std::string name;    // header without its unit
  std::string unit;    // "" when none was given
  // The unit came from a name suffix (`force_n`, `Load_kN`, `timeMs`) or the whole name (`lbs`)
  // rather than from brackets or a units row.
  bool unit_from_name = false;
};

// A delimited table as read: column-major numeric values, the 1-based file line of every row.
struct Table {
  std::string source;
  char delimiter = ',';
  bool decimal_comma = false;
  int header_line = 0;
  std::vector<TableColumn> columns;
  std::vector<std::vector<double>> values;  // values[column][row]
  std::vector<int> lines;                   // lines[row]
  // With ParseOptions::skip_bad_lines: the 1-based lines skipped as malformed, and why the first
  // one was.
  std::vector<int> skipped_lines;
  std::string first_skip_reason;
};

struct ParseOptions {
  // Skip malformed data lines (wrong field count, unterminated quote, empty or non-numeric value)
  // instead of refusing the file; they are listed in Table::skipped_lines.
  bool skip_bad_lines = false;
};

Table parse_table(const std::string& text, const std::string& source, const ParseOptions& opt = {});
Table read_table(const std::string& path, const ParseOptions& opt = {});

// "skipped 3 malformed lines (17, 40, 41): <reason of the first>" (at most 10 line numbers), or ""
// when nothing was skipped.
std::string skipped_lines_summary(const Table& table);

// Factor converting a force in `unit` to N (N, mN, kN, gf/g, kgf/kg, lbf/lb/lbs); throws
// std::invalid_argument.
double force_unit_to_n(const std::string& unit);
// Whether force_unit_to_n knows the unit.
bool is_force_unit(const std::string& unit);
// Factor converting a time in `unit` to s (s, ms, min, "" = s); throws std::invalid_argument.
double time_unit_to_s(const std::string& unit);

// Which columns to use; empty strings / lists mean auto-detection. A name matches a column's
// name or its full header, case-insensitively.
struct ColumnChoice {
  std::string time;
  std::string force;
  std::vector<std::string> adc;
};

// A log's signals in SI units. `adc` holds one column per sensor channel, named by its header.
struct LogStream {
  std::string source;
  bool has_time = false;
  bool has_force = false;
  std::vector<double> time_s;
  std::vector<double> force_n;
  std::vector<std::string> adc_names;
  std::vector<std::vector<double>> adc;  // adc[channel][row]
  std::vector<int> lines;
};

// Picks and converts the columns. `need_force` / `need_adc` say what this log must provide;
// `adc_full_code` bounds the ADC values (2^bits − 1); `sensor_names` (the hand's) also mark ADC
// columns during auto-detection. Times must be strictly increasing.
LogStream select_columns(const Table& table, const ColumnChoice& choice, bool need_time,
                         bool need_force, bool need_adc, int adc_full_code,
                         const std::vector<std::string>& sensor_names = {});

// The ADC column of `sensor` in `stream` (index into adc / adc_names):
//  - a single ADC column is the sensor's whatever it is called, unless it carries the name of
//    another of `hand_sensors` (then it is refused as a likely mix-up);
//  - with several, the column named `sensor` (case-insensitive), else the only column whose name
//    contains it (`adc_thumb` for `thumb`).
// With an empty `sensor` a single column is returned and several are refused. Errors name
// `stream.source`, `header_line` and the columns there are.
int sensor_column(const LogStream& stream, const std::string& sensor, int header_line,
                  const std::vector<std::string>& hand_sensors = {});

}  // namespace foldhand::calibrate
