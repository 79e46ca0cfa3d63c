// libFuzzer target: this project's Quickhull against Qhull on the same points, the contract
// check_hull of fuzz/contracts.hpp (see fuzz/README.md).
#include "fuzz/contracts.hpp"

FOLDHAND_FUZZ_TARGET("hull")
