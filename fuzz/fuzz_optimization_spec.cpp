// libFuzzer target: the contract of fuzz/contracts.hpp for the "optimization_spec" reader (see
// fuzz/README.md).
#include "fuzz/contracts.hpp"

FOLDHAND_FUZZ_TARGET("optimization_spec")
