#pragma once
// JSON views of spring designs, analyses and tuner results, with units in the key names (mm, deg,
// MPa, N·mm/rad, N/mm): what `foldhand springs … --json` prints and an optimisation report embeds.
#include <nlohmann/json.hpp>

#include "optimize/springs/tuner.hpp"

namespace foldhand::optimize::springs {

nlohmann::json to_json(const TorsionSpringDesign& s);
// The design, its rates (`rate_nmm_per_rad` under `m`, plus both forms) and its stresses.
nlohmann::json to_json(const TorsionSpringDesign& s, const TorsionAnalysis& a);
nlohmann::json to_json(const TorsionProposal& p);
nlohmann::json to_json(double target_nm_per_rad, const TorsionSpace& sp, const TorsionSearch& r);

nlohmann::json to_json(const ExtensionSpringDesign& s);
nlohmann::json to_json(const ExtensionSpringDesign& s, const ExtensionAnalysis& a);
nlohmann::json to_json(const ExtensionProposal& p);
nlohmann::json to_json(double target_n_per_m, const ExtensionSpace& sp, const ExtensionSearch& r);

}  // namespace foldhand::optimize::springs
