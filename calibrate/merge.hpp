#pragma once
// `foldhand calibrate merge`: calibrations of different sensors (fitted on different days, from
// different logs) combined into one file for the firmware. Each sensor keeps its own provenance
// (date, options, log files and their SHA-256).
//
// Refused unless told which wins: a sensor in more than one input (`prefer`: the first listed
// input that holds it wins; `prefer_newest`: the latest date wins, which needs every copy dated
// and one latest) — identical copies are not a conflict; sensors fitted for different front ends
// (without a hand every sensor must share one front end; with a hand each must match its hand
// sensor's, as the firmware requires).
#include <string>
#include <vector>

#include "calibrate/calibration.hpp"
#include "model/hand/hand.hpp"

namespace foldhand::calibrate {

struct MergeInput {
  std::string source;  // file name, as given
  std::string sha256;  // of its bytes (recorded in the merged file's inputs)
  CalibrationSet set;
};

struct MergeOptions {
  std::vector<std::string> prefer;  // sources, most preferred first
  bool prefer_newest = false;
  const model::Hand* hand = nullptr;  // check front ends against it, order sensors as it does
  std::string hand_source;            // for messages
  std::string options_text;           // recorded as the merged file's options
};

struct MergeResult {
  CalibrationSet set;
  std::vector<std::string> notes;  // which copy won, sensors the hand does not have
};

// Throws InputError naming the inputs and the sensor on a refused merge.
MergeResult merge_calibrations(const std::vector<MergeInput>& inputs, const MergeOptions& opt);

}  // namespace foldhand::calibrate
