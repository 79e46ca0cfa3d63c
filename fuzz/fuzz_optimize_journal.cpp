// libFuzzer target: the contract of fuzz/contracts.hpp for the "optimize_journal" reader (see
// fuzz/README.md).
#include "fuzz/contracts.hpp"

FOLDHAND_FUZZ_TARGET("optimize_journal")
