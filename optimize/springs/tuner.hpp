#pragma once
// The spring tuner: for a target rate within a space, enumerate springs a spring maker can wind
// (standard wire diameters, outer diameters on a mandrel grid, coils in quarter turns), keep those
// that fit the space and stay within the allowable stress at the working deflection, and rank them
// by rate error, then stress margin.
//
// Ranking: by |relative rate error|; when `rate_tolerance` > 0, errors are compared in bands of
// that width (floor(|err|/tol)), so within a band the spring with the larger stress margin comes
// first. With the default tolerance 0 the order is by rate error alone (to 1e-9), margin breaking
// ties.
#include <cstddef>
#include <optional>
#include <vector>

#include "optimize/springs/extension.hpp"
#include "optimize/springs/torsion.hpp"

namespace foldhand::optimize::springs {

struct GridOptions {
  double od_step_m = 0.1e-3;  // outer diameters are integer multiples of this
  double coil_step = 0.25;    // coils are integer multiples of this
  double min_coils = 1.0;
  double min_index = 4.0;       // C = D/d window: below 4 the wire is hard to coil, above ~16 the
  double max_index = 16.0;      // coils tangle and tolerances grow (Shigley §10-2 gives 4–12 for
                                // compression springs; the paper's base spring has C = 11.5)
  double rate_tolerance = 0;    // relative band width for ranking (0: strict rate-error order)
  std::vector<double> wires_m;  // empty: standard_wire_diameters_m()
};

struct TorsionSpace {
  double max_outer_diameter_m = 0;
  double max_coils = 0;
  double leg1_m = 0, leg2_m = 0;
  double working_deflection_rad = 0;        // wind-up from free at the worst working point
  std::optional<double> arbor_diameter_m;   // the wound inner diameter must clear it
  std::optional<double> max_body_length_m;  // wound body length must fit
  model::WireMaterial material = model::WireMaterial::kMusicWire;
  RateModel rate_model = RateModel::kIdeal;
  GridOptions grid;
};

struct TorsionProposal {
  TorsionSpringDesign design;
  double rate_nm_per_rad;  // under the space's rate model
  double rate_error;       // (rate − target)/target
  TorsionAnalysis analysis;
};

struct TorsionSearch {
  std::vector<TorsionProposal> proposals;  // best first, at most top_k
  std::size_t considered = 0;              // springs enumerated
  std::size_t feasible = 0;                // of those, within space and allowable
};

// Throws InputError naming the space's key when the space is malformed (e.g. max_od_mm ≤ 0).
TorsionSearch propose_torsion_springs(double target_nm_per_rad, const TorsionSpace& space,
                                      std::size_t top_k = 5);
// For the optimiser: the best real spring for a rate, or nullopt when none fits the space.
std::optional<TorsionProposal> best_torsion_spring(double target_nm_per_rad,
                                                   const TorsionSpace& space);

struct ExtensionSpace {
  double max_outer_diameter_m = 0;
  double max_coils = 0;            // body coils
  double working_extension_m = 0;  // beyond the free length, at the worst point
  double initial_tension_n = 0;
  std::optional<double> max_free_length_m;  // inside the hooks
  model::WireMaterial material = model::WireMaterial::kMusicWire;
  GridOptions grid;
};

struct ExtensionProposal {
  ExtensionSpringDesign design;
  double rate_n_per_m;
  double rate_error;
  ExtensionAnalysis analysis;
};

struct ExtensionSearch {
  std::vector<ExtensionProposal> proposals;
  std::size_t considered = 0;
  std::size_t feasible = 0;
};

ExtensionSearch propose_extension_springs(double target_n_per_m, const ExtensionSpace& space,
                                          std::size_t top_k = 5);
std::optional<ExtensionProposal> best_extension_spring(double target_n_per_m,
                                                       const ExtensionSpace& space);

}  // namespace foldhand::optimize::springs
