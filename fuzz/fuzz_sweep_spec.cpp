// libFuzzer target: the contract of fuzz/contracts.hpp for the "sweep_spec" reader (see
// fuzz/README.md).
#include "fuzz/contracts.hpp"

FOLDHAND_FUZZ_TARGET("sweep_spec")
