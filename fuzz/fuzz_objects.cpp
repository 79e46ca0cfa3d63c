// libFuzzer target: the contract of fuzz/contracts.hpp for the "objects" reader (see
// fuzz/README.md).
#include "fuzz/contracts.hpp"

FOLDHAND_FUZZ_TARGET("objects")
