#pragma once
// From lab logs to a calibration set: read, align (two-stream), preprocess, fit every sensor.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "calibrate/alignment.hpp"
#include "calibrate/calibration.hpp"
#include "calibrate/fit.hpp"
#include "calibrate/log_reader.hpp"
#include "calibrate/preprocess.hpp"
#include "calibrate/series.hpp"
#include "model/hand/hand.hpp"

namespace foldhand::calibrate {

// Logs of one named sensor (`fit --log SENSOR=FILE`, `fit --pair SENSOR=TESTER,CONTROLLER`):
// either a single-file log or a two-stream pair. The sensor's ADC column is chosen by
// sensor_column() (log_reader.hpp): the only one, or the one named (or uniquely containing) it.
struct SensorLog {
  std::string sensor;
  std::string log;                         // single-file log, or
  std::string tester_log, controller_log;  // a two-stream pair
};

struct FitRequest {
  std::vector<std::string> logs;       // single-file logs (time optional, force, ADC column(s))
  std::string tester_log;              // two-stream: tester (time, force) ...
  std::string controller_log;          // ... and controller (time, ADC per sensor)
  std::string sensor;                  // sensor name / ADC column to fit ("" = every ADC column)
  std::vector<SensorLog> sensor_logs;  // per-sensor logs, besides the above
  std::string date;                    // day the logs were taken, YYYY-MM-DD ("" = undated)
  bool skip_bad_lines = false;         // skip (and report) malformed lines instead of refusing
  ColumnChoice columns;
  PreprocessOptions preprocess;
  FitOptions fit;
  AlignmentOptions alignment;
  std::string options_text;  // recorded as provenance
  // Progress messages (one line each), e.g. printed on stderr by the CLI; may be empty.
  std::function<void(const std::string&)> progress;
};

struct CalibrationRun {
  CalibrationSet set;
  std::vector<SensorSeries> series;  // per sensor, as fitted
  std::vector<SensorFit> fits;
  // Two-stream alignments, one per pair, with the sensor under test.
  std::vector<std::pair<std::string, Alignment>> alignments;
};

// Throws InputError on bad input (file:line and column named).
CalibrationRun run_calibration(const FitRequest& req, const model::Hand& hand);

// The front end for a sensor: the hand's sensor of that name, else — when all the hand's sensors
// share one front end — that one. Throws InputError otherwise.
model::SensorFrontEnd front_end_for(const model::Hand& hand, const std::string& sensor);

}  // namespace foldhand::calibrate
