// libFuzzer target: the contract of fuzz/contracts.hpp for the "contacts_csv" reader (see
// fuzz/README.md).
#include "fuzz/contracts.hpp"

FOLDHAND_FUZZ_TARGET("contacts_csv")
