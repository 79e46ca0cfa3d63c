#pragma once
// A scalar of the hand file named by its dotted key path, exactly as error messages spell keys:
//   palm.layer_offset_d_mm
//   palm.frames[thumb].abduction_max_deg        (list element by its `name` …)
//   fingers[1].phalanges[0].length_mm           (… or by 0-based index)
//   fingers[index].base.spring.rate_nmm_per_rad
//   fingers[thumb].mount.position_mm[2]         (element of a number list)
// Values are read and written in the key's own file unit (`_mm`, `_deg`, …): a designer writes
// bounds in the units of the file. Paths are walked over the hand file's schema (hand_schema.hpp),
// the keys a canonical file holds; a value set is checked and converted as the reader checks and
// converts it (its bound in the file unit, integers whole), and the edited Hand validated as a
// struct (validate_hand), so an optimiser or sweep can never build a hand that the file format
// would refuse, without writing or parsing any YAML.
//
// Torsion springs: setting `…spring.rate_nmm_per_rad` on a spring given by wire geometry replaces
// the geometry by the rate (the optimiser sizes rates; optimize/springs names real springs later).
#include <string>
#include <utility>
#include <vector>

#include "model/hand/hand.hpp"

namespace foldhand::model::inline hand {

struct HandParameterValue {
  std::string path;
  double value = 0;  // in the key's file unit
};

// Throws InputError(source, line, key, …) naming `path` when it does not lead to a number in the
// hand's canonical file (the message lists the valid keys at the point where it went wrong).
double get_hand_parameter(const Hand& hand, const std::string& path,
                          const std::string& source = "<hand>", int line = 0);

// All values applied at once, then the hand re-read and validated; errors name `source` and the
// path (and `line` if the caller knows where the path was written).
Hand set_hand_parameters(const Hand& hand, const std::vector<HandParameterValue>& values,
                         const std::string& source = "<hand>", int line = 0);

// Whether a value at `path` can move the palm mechanism (its geometry, springs, tendons or any
// servo, the palm's among them): callers that precompute a palm fold table or palm constraints for
// a whole study or optimisation reuse them only when no varied path does.
bool parameter_moves_palm(const std::string& path);

// Every scalar path of the hand's canonical file (for `--help`-style listings and suggestions).
std::vector<std::string> list_hand_parameters(const Hand& hand);

}  // namespace foldhand::model::inline hand
