#pragma once
// The entry of libfoldhand_ipopt.so (jet_nlp_ipopt.cpp), which jet_nlp.cpp loads with dlopen on
// the first solve. Both sides are this build's code, so the C++ types pass as they are; only
// exceptions are kept from crossing (their message comes back in `error`, status 1).
#include <string>
#include <vector>

#include "model/solvers/jet_nlp.hpp"

extern "C" int foldhand_jet_nlp_ipopt(const foldhand::model::JetNlpCallbacks* cb,
                                      const foldhand::model::JetNlpBounds* bounds,
                                      const std::vector<double>* start,
                                      const foldhand::model::JetNlpOptions* options,
                                      foldhand::model::JetNlpResult* out, std::string* error);

namespace foldhand::model::inline solvers {
using JetNlpModuleEntry = decltype(&foldhand_jet_nlp_ipopt);
inline constexpr const char* kJetNlpModuleEntry = "foldhand_jet_nlp_ipopt";
}  // namespace foldhand::model::inline solvers
