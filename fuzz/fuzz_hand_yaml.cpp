// libFuzzer target: the contract of fuzz/contracts.hpp for the "hand_yaml" reader (see
// fuzz/README.md).
#include "fuzz/contracts.hpp"

FOLDHAND_FUZZ_TARGET("hand_yaml")
