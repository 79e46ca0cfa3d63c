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
};

Table parse_table(const std::string& text, const std::string& source);
Table read_table(const std::string& path);

// Factor converting a force in `unit` to N (N, mN, kN, gf, kgf, lbf); throws std::invalid_argument.
double force_unit_to_n(const std::string& unit);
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

}  // namespace foldhand::calibrate
