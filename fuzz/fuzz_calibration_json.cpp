// libFuzzer target: the contract of fuzz/contracts.hpp for the "calibration_json" reader (see
// fuzz/README.md).
#include "fuzz/contracts.hpp"

FOLDHAND_FUZZ_TARGET("calibration_json")
