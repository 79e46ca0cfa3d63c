#pragma once
// The human-readable side of a calibration run: a Markdown report and, per sensor, a PNG plot
// (data by cycle and branch, fitted curve, 95 % band; residuals against force) drawn by gnuplot
// (`pngcairo` terminal). Plot data and script go to a temporary directory inside the report
// directory; the PNG is renamed into place only when gnuplot succeeded.
#include <string>

#include "calibrate/pipeline.hpp"

namespace foldhand::calibrate {

// Markdown text of the report; `plots` says whether per-sensor images are linked.
std::string report_markdown(const CalibrationRun& run, bool plots);

// Writes report.md and one PNG per sensor, `<dir>/<sensor>.png`, into `dir` (created if needed).
// Throws std::runtime_error if gnuplot is missing or fails (naming the first PNG not drawn).
void write_report(const CalibrationRun& run, const std::string& dir);

// True if `gnuplot` is an executable on PATH.
bool gnuplot_available();

}  // namespace foldhand::calibrate
